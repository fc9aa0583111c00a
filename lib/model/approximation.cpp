// approximation.cpp: placeholder until implemented.
#include "model/approximation.hpp"
