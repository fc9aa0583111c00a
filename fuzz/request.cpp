// request.cpp: fuzz target of the request path — a client's byte stream framed into lines as the
// session frames it, each parsed, validated and dispatched into the real API methods on an
// engine with the null driver. One rig per process, rebuilt after every input that may have
// changed it, so every input starts from the same pristine rig (and runs as it would alone).
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "codec/settings_json.hpp"
#include "framing.hpp"
#include "fuzz_rig.hpp"
#include "rpc/dispatch.hpp"
#include "schema/loop_json.hpp"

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

// What a line may have done to the rig, from the daemon's own planning of the line (the same
// parser and JSON-RPC rules as rpc::Server::handle_line) on a dispatcher that knows only the
// read-only methods, and the real reply: a request planned as a call is read-only; a parse error
// or an invalid request runs nothing; a request for any other method either got an error reply
// (refused: it must have changed nothing — checked) or may have changed the rig (a result, or a
// notification, whose outcome is not seen).
enum class Effect { kNone, kRefused, kChanged };

class ChangeProbe {
 public:
  explicit ChangeProbe(std::size_t max_batch) : dispatcher_(max_batch) {
    for (const char* name : kReadOnly) {
      dispatcher_.add(name, [](const nlohmann::json&, rpc::CallContext&) { return nullptr; });
    }
  }
  Effect effect(const std::string& line, const std::string& reply) const {
    const rpc::Plan plan = dispatcher_.plan(line);
    std::vector<bool> called(plan.replies.size(), false);
    for (const rpc::Call& c : plan.calls)
      called[c.slot] = true;
    // The real reply's elements, one per request that is answered, in request order.
    std::vector<nlohmann::json> answers;
    if (!reply.empty()) {
      nlohmann::json r = nlohmann::json::parse(reply);  // checked by check_reply
      if (r.is_array()) {
        for (auto& a : r)
          answers.push_back(std::move(a));
      } else {
        answers.push_back(std::move(r));
      }
    }
    Effect effect = Effect::kNone;
    std::size_t next = 0;  // the answer of the next answered request
    for (std::size_t i = 0; i < plan.replies.size(); ++i) {
      const nlohmann::json& planned = plan.replies[i];
      const bool answered = called[i] ? !is_notification(plan, i) : !planned.is_null();
      const nlohmann::json* answer = nullptr;
      if (answered) {
        if (next >= answers.size()) harness_failure("fewer replies than answered requests");
        answer = &answers[next++];
      }
      if (called[i]) continue;                         // read-only
      if (planned.is_null()) return Effect::kChanged;  // a notification of another method
      if (planned["error"].value("code", 0) != rpc::code::kMethodNotFound) continue;  // invalid
      if (answer->contains("error")) {
        effect = Effect::kRefused;
      } else {
        return Effect::kChanged;
      }
    }
    return effect;
  }

 private:
  static bool is_notification(const rpc::Plan& plan, std::size_t slot) {
    for (const rpc::Call& c : plan.calls)
      if (c.slot == slot) return c.notification;
    return false;
  }
  static void harness_failure(const std::string& what) { fuzz::harness_failure(what); }
  rpc::Dispatcher dispatcher_;
};

// What the requests can change: the engine's settings and state, the persisted tunables (in
// memory and on disk). Equal before and after a refused request, or the refusal changed something.
std::string fingerprint(fuzz::Rig& rig) {
  const engine::Settings s = rig.engine->settings();
  const engine::Status st = rig.engine->status();
  nlohmann::json f = {
      {"frame", api::frame_json(s)},
      {"mode", api::mode_json(s.trajectory)},
      {"window", api::window_json(s)},
      {"drift", api::drift_json(s.drift)},
      {"limits", api::limits_json(s.limits)},
      {"correction", api::correction_json(s)},
      {"loops", {to_json(s.loops[0]), to_json(s.loops[1])}},
      {"model", api::model_json(s)},  // both axes' loops, families and minor-loop laws
      {"hce_enabled", s.hce_enabled},
      {"z", s.z_volts_per_nm},
      {"profile", s.profile},
      {"state", static_cast<int>(st.state)},
      {"fault", static_cast<int>(st.fault)},
      {"tunables", rig.persistence.tunables()},
  };
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(rig.cfg.state_dir, ec)) {
    std::error_code size_ec;
    f["files"].push_back({e.path().filename().string(), e.file_size(size_ec)});
  }
  return f.dump();
}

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
  static const std::string pristine = fingerprint(*rig);
  bool changed = false, refused = false;
  for (const std::string& line : lines) {
    const std::string reply = rig->server->handle_line(line, call);
    if (!reply.empty()) check_reply(reply);
    if (changed) continue;
    const Effect e = probe.effect(line, reply);
    changed = e == Effect::kChanged;
    refused = refused || e == Effect::kRefused;
  }
  // The daemon's rule: a rejected request changes nothing. Checked (so that the rig need not be
  // rebuilt after it) unless something else may have changed the rig anyway.
  if (!changed && refused && fingerprint(*rig) != pristine)
    fuzz::harness_failure("a refused request changed the daemon's state");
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
