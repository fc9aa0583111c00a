// output_page.cpp: fuzz target of the persisted-output page (issue 10 item 2) — any bytes as the
// memory-mapped page a crashed daemon left behind, decoded by engine::decode: refused with a
// kind and a message, or decoded into a record that re-encodes to itself; and the same bytes
// read as a record's fields, encoded, must decode back to them or be refused as out of range.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "engine/output_page.hpp"
#include "harness.hpp"

namespace {

using namespace spmscan::engine;
using spmscan::fuzz::harness_failure;

bool same(const PageRecord& a, const PageRecord& b) {
  return a.pid == b.pid && a.boot == b.boot && a.started_unix_ns == b.started_unix_ns &&
         a.heartbeat == b.heartbeat && a.mono_ns == b.mono_ns && a.unix_ns == b.unix_ns &&
         a.state == b.state && a.fault == b.fault && a.volts == b.volts &&
         a.amplifier_enable == b.amplifier_enable && a.parked == b.parked && a.clean == b.clean;
}

void check_refusal(const PageResult& r) {
  if (r.error().message.empty()) harness_failure("a refused page without a message");
  if (page_error_name(r.error().kind) == nullptr) harness_failure("a refusal kind without a name");
}

// Reads a T from the input at `*at` (zeros past its end).
template <typename T>
T take(const std::uint8_t* data, std::size_t size, std::size_t* at) {
  unsigned char bytes[sizeof(T)] = {};
  for (std::size_t i = 0; i < sizeof(T) && *at < size; ++i)
    bytes[i] = data[(*at)++];
  T v;
  std::memcpy(&v, bytes, sizeof v);
  return v;
}

// The input's bytes as a record's fields, through encode and decode.
void round_trip_fields(const std::uint8_t* data, std::size_t size) {
  std::size_t at = 0;
  PageRecord r;
  r.pid = take<std::uint64_t>(data, size, &at);
  for (auto& b : r.boot)
    b = take<std::uint8_t>(data, size, &at);
  r.started_unix_ns = take<std::int64_t>(data, size, &at);
  r.heartbeat = take<std::uint64_t>(data, size, &at);
  r.mono_ns = take<std::int64_t>(data, size, &at);
  r.unix_ns = take<std::int64_t>(data, size, &at);
  for (double& v : r.volts)
    v = take<double>(data, size, &at);
  r.state = static_cast<State>(take<std::uint8_t>(data, size, &at));  // any byte: range-checked
  r.fault = static_cast<Fault>(take<std::uint8_t>(data, size, &at));
  const auto flags = take<std::uint8_t>(data, size, &at);
  r.amplifier_enable = (flags & 1) != 0;
  r.parked = (flags & 2) != 0;
  r.clean = (flags & 4) != 0;
  const std::uint64_t sequence = take<std::uint64_t>(data, size, &at);
  const auto page = encode(r, sequence);
  const PageResult back = decode(page.data(), page.size());
  if (sequence % 2 != 0) {  // a writer stopped inside the record
    if (back || back.error().kind != PageError::kTorn) harness_failure("an odd sequence accepted");
    return;
  }
  if (!back) {
    check_refusal(back);
    if (back.error().kind != PageError::kOutOfRange)
      harness_failure("an encoded record refused: " + back.error().message);
    return;
  }
  if (!same(back.value(), r)) harness_failure("decode(encode(r)) differs from r");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const auto boot = this_boot_id();
  const PageResult decoded = decode(static_cast<const void*>(data), size);
  if (decoded) {
    (void)should_resume_outputs(decoded.value(), boot);
    const auto page = encode(decoded.value(), 2);
    const PageResult again = decode(page.data(), page.size());
    if (!again || !same(again.value(), decoded.value()))
      harness_failure("a decoded page does not re-encode to itself");
  } else {
    check_refusal(decoded);
  }
  round_trip_fields(data, size);
  return 0;
}
