// properties.cpp: placeholder until implemented.
#include "model/properties.hpp"
