// main.cpp: spmscand's entry point (see service/app.hpp).
#include "service/app.hpp"

int main(int argc, char** argv) {
  return spmscan::service::run(argc, argv);
}
