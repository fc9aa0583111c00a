// client_wait.cpp: following a scan through status.update notifications, with a progress bar.
#include "client_wait.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>

#include "client_print.hpp"

namespace spmscan::cli {

using nlohmann::json;

namespace {

constexpr int kBarWidth = 40;

// Where status.get and status.update hold what the wait follows (docs/api.md).
const json::json_pointer kState("/state"), kFault("/fault/text"), kFrame("/scan/frame"),
    kLine("/scan/line"), kProgress("/scan/progress");
// How often the wait looks for SIGINT between notifications.
constexpr std::chrono::milliseconds kPoll{250};

// The scan's place as the merged status tells it. `frame` counts frames completed since
// scan.start; the first push may still show the previous scan's count, so the count is taken
// relative to the lowest value seen (a fresh scan starts at 0, below any stale count).
class Follower {
 public:
  Follower(std::uint64_t frames, bool tty) : frames_(frames), tty_(tty) {}

  // Takes in one update; returns the outcome once the wait is over, else "".
  std::string update(const json& params) {
    status_.update(params, true);
    const auto frame = status_.value(kFrame, std::uint64_t{0});
    const std::string state = status_.value(kState, std::string());
    if (!started_ || frame < base_) {
      started_ = true;
      base_ = frame;
      shown_frame_ = frame;
      shown_decile_ = 0;
    }
    if (state == "correcting" || state == "approach" || state == "scanning" || state == "paused") {
      active_ = true;
    }
    draw(frame, state);
    if (frame - base_ >= frames_) return "complete";
    if (state == "fault") return "fault";
    if (active_ && (state == "idle" || state == "parking")) return "stopped";
    return "";
  }

  // Ends the progress display (the bar keeps its last state on its own line).
  void finish() const {
    if (tty_ && started_) std::cerr << "\n";
  }

  const json& status() const { return status_; }
  std::uint64_t completed() const { return started_ ? completed_frame() - base_ : 0; }

 private:
  std::uint64_t frames_;
  bool tty_;
  json status_ = json::object();
  bool started_ = false, active_ = false;
  std::uint64_t base_ = 0, shown_frame_ = 0;
  int shown_decile_ = 0;

  std::uint64_t completed_frame() const { return status_.value(kFrame, std::uint64_t{0}); }

  void draw(std::uint64_t frame, const std::string& state) {
    const double progress = status_.value(kProgress, 0.0);
    const auto line = status_.value(kLine, std::uint64_t{0});
    // Before the scan proper (correction, approach) the progress is not the frame's.
    if (state != "scanning" && state != "paused") {
      if (tty_) std::cerr << "\r\x1b[K" << state << " …" << std::flush;
      return;
    }
    if (tty_) {
      // A completed frame shows full until the next one has begun.
      const bool just_done = frame - base_ >= frames_;
      std::cerr << "\r\x1b[K"
                << progress_line(just_done ? 1.0 : progress, just_done ? frame : frame + 1, line,
                                 kBarWidth)
                << std::flush;
      return;
    }
    for (; shown_frame_ < frame; ++shown_frame_, shown_decile_ = 0)
      std::cerr << "frame " << shown_frame_ + 1 << ": 100 %\n";
    const int decile = std::clamp(static_cast<int>(std::floor(progress * 10.0)), 0, 9);
    if (decile > shown_decile_ && frame - base_ < frames_) {
      shown_decile_ = decile;
      std::cerr << "frame " << frame + 1 << ": " << decile * 10 << " %  (line " << line << ")\n";
    }
  }
};

}  // namespace

int wait_for_frames(Connection& c, const ClientOptions& o, const WaitOptions& w) {
  c.catch_interrupts();
  const auto t0 = std::chrono::steady_clock::now();
  c.call("status.subscribe", {{"rate_hz", w.rate_hz}});
  Follower f(w.frames, isatty(STDERR_FILENO) == 1);
  std::string outcome;
  while (outcome.empty()) {
    std::optional<json> n = c.next_notification(kPoll);
    if (c.interrupted()) {
      outcome = "interrupted";
    } else if (n && n->value("method", "") == "status.update" && (*n)["params"].is_object()) {
      outcome = f.update((*n)["params"]);
    }
  }
  f.finish();
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - t0;
  const json& s = f.status();
  json summary = {{"outcome", outcome},
                  {"frames_completed", f.completed()},
                  {"elapsed_s", std::round(elapsed.count() * 1000.0) / 1000.0},
                  {"state", s.value(kState, json())},
                  {"frame", s.value(kFrame, json())},
                  {"line", s.value(kLine, json())},
                  {"progress", s.value(kProgress, json())},
                  {"fault", s.value(kFault, json())}};
  print_result(summary, o.json, std::cout);
  if (outcome == "complete") return 0;
  if (outcome == "interrupted") return kExitInterrupted;
  std::cerr << "spmscan: the scan ended before " << w.frames << " frame(s) completed: state "
            << value_text(summary["state"]) << ", fault " << value_text(summary["fault"]) << "\n";
  return 1;
}

}  // namespace spmscan::cli
