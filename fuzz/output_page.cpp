// output_page.cpp: fuzz target of the persisted-output page decoder (issue 10 item 2) — any bytes
// as the memory-mapped page a crashed daemon left behind: refused with a message or decoded,
// never trusted blindly, never a crash. Built only once daemon/engine/output_page.hpp exists
// (fuzz/targets.cmake). Assumes helper h4's `spmscan::engine::decode(const void*, std::size_t)`;
// if the decoder lands under another name, this call is the one line to change.
#include <cstddef>
#include <cstdint>

#include "engine/output_page.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace spmscan::engine;
  const auto decoded = decode(static_cast<const void*>(data), size);
  (void)decoded;
  return 0;
}
