// request.cpp: fuzz target of the request path — a client's byte stream framed into lines as the
// session frames it, each parsed, validated and dispatched into the real API methods on an
// engine with the null driver. One rig per process, rebuilt after every input that may have
// changed it, so every input starts from the same pristine rig (and runs as it would alone).
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "framing.hpp"
#include "fuzz_rig.hpp"
#include "rpc/dispatch.hpp"

namespace {

using namespace spmscan;

// Every reply must be one JSON value: an object, or a non-empty array of objects (a batch).
void check_reply(const std::string& reply) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(reply);
  } catch (const nlohmann::json::exception& e) {
    fuzz::harness_failure("reply is not JSON (" + std::string(e.what()) + "): " + reply);
  }
  const bool ok = j.is_object() || (j.is_array() && !j.empty());
  if (!ok) fuzz::harness_failure("reply is neither an object nor a batch: " + reply);
}

// The methods that only read (a call to one changes nothing, whatever its params). Any other
// name, known or not, counts as a change: the list errs on the side of a rebuild.
constexpr std::array kReadOnly{"server.info", "status.get", "scan.frame.get", "scan.mode.get",
                               "model.get",   "drift.get",  "limits.get"};

// Whether a line may change the rig: the daemon's own planning of the line (the same parser
// and JSON-RPC rules as rpc::Server::handle_line) on a dispatcher that knows only the read-only
// methods. A request planned as a call is read-only; a parse error or an invalid request runs
// nothing; a request for a method this dispatcher does not know (answered "not found", or a
// notification) may have run a real method.
class ChangeProbe {
 public:
  explicit ChangeProbe(std::size_t max_batch) : dispatcher_(max_batch) {
    for (const char* name : kReadOnly) {
      dispatcher_.add(name, [](const nlohmann::json&, rpc::CallContext&) { return nullptr; });
    }
  }
  bool may_change(const std::string& line) const {
    const rpc::Plan plan = dispatcher_.plan(line);
    std::vector<bool> called(plan.replies.size(), false);
    for (const rpc::Call& c : plan.calls)
      called[c.slot] = true;
    for (std::size_t i = 0; i < plan.replies.size(); ++i) {
      if (called[i]) continue;
      const nlohmann::json& r = plan.replies[i];
      if (r.is_null()) return true;  // a notification of a method outside the list
      const auto& e = r["error"];
      if (e.is_object() && e.value("code", 0) == rpc::code::kMethodNotFound) return true;
    }
    return false;
  }

 private:
  rpc::Dispatcher dispatcher_;
};

// Every this many inputs the rig is rebuilt anyway: its life stays bounded even if a read-only
// call were to leave something behind (which the replies would then show).
constexpr std::uint64_t kRebuildEvery = 1u << 16;

std::unique_ptr<fuzz::Rig> make_rig() {
  return std::make_unique<fuzz::Rig>(fuzz::scratch_dir() + "/request");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static std::unique_ptr<fuzz::Rig> rig = make_rig();
  static const ChangeProbe probe(rig->cfg.api.max_batch);
  static std::uint64_t inputs = 0;
  bool too_long = false;
  const auto lines =
      fuzz::session_lines(std::string_view(reinterpret_cast<const char*>(data), size),
                          rig->cfg.api.max_line_bytes, &too_long);
  rpc::CallContext call{1};
  bool changed = false;
  for (const std::string& line : lines) {
    changed = changed || probe.may_change(line);
    const std::string reply = rig->server->handle_line(line, call);
    if (!reply.empty()) check_reply(reply);
  }
  // A line beyond max_line_bytes: the session answers a parse error and closes; nothing more
  // of this stream reaches the methods (session_lines stopped there).
  (void)too_long;
  // Rebuilt here, in the input that changed it (its teardown is part of this input's run), so
  // that the next input starts from a pristine rig.
  if (changed || ++inputs % kRebuildEvery == 0) {
    rig.reset();
    rig = make_rig();
  }
  return 0;
}
