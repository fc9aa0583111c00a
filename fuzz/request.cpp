// request.cpp: fuzz target of the request path — a client's byte stream framed into lines as the
// session frames it, each parsed, validated and dispatched into the real API methods on an
// engine with the null driver (a fresh rig per input, so every input runs the same way).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "framing.hpp"
#include "fuzz_rig.hpp"

namespace {

// Every reply must be one JSON value: an object, or a non-empty array of objects (a batch).
void check_reply(const std::string& reply) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(reply);
  } catch (const nlohmann::json::exception& e) {
    spmscan::fuzz::harness_failure("reply is not JSON (" + std::string(e.what()) + "): " + reply);
  }
  const bool ok = j.is_object() || (j.is_array() && !j.empty());
  if (!ok) spmscan::fuzz::harness_failure("reply is neither an object nor a batch: " + reply);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace spmscan;
  fuzz::Rig rig(fuzz::scratch_dir() + "/request");
  bool too_long = false;
  const auto lines =
      fuzz::session_lines(std::string_view(reinterpret_cast<const char*>(data), size),
                          rig.cfg.api.max_line_bytes, &too_long);
  rpc::CallContext call{1};
  for (const std::string& line : lines) {
    const std::string reply = rig.server->handle_line(line, call);
    if (!reply.empty()) check_reply(reply);
  }
  // A line beyond max_line_bytes: the session answers a parse error and closes; nothing more
  // of this stream reaches the methods (session_lines stopped there).
  (void)too_long;
  return 0;
}
