// loop_json.cpp: placeholder until implemented.
#include "schema/loop_json.hpp"
