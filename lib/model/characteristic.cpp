// characteristic.cpp: placeholder until implemented.
#include "model/characteristic.hpp"
