// fourier.cpp: placeholder until implemented.
#include "model/fourier.hpp"
