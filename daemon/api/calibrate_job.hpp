// calibrate_job.hpp: the calibration run in progress — its own thread, its state, its cancellation.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "calib/calib_identify.hpp"
#include "calib/calib_sequence.hpp"
#include "codec/model_profile.hpp"
#include "engine/play.hpp"
#include "model/result.hpp"

namespace spmscan::api {

/// The most samples one axis's sequence may have (its play buffers hold four doubles per
/// sample: 160 MB at this size).
inline constexpr std::size_t kMaxCalibSamples = 5'000'000;

/// Where a calibration run is.
enum class CalibState : std::uint8_t {
  kIdle,         ///< none has run since the daemon started
  kRunning,      ///< playing an axis's sequence through the driver
  kIdentifying,  ///< fitting (calib_identify), or saving the profile
  kDone,         ///< identified and saved
  kFailed,       ///< ended by an error (status "error" says which)
  kCancelled,    ///< calibrate.cancel ended it: nothing saved
};
/// "idle", "running", "identifying", "done", "failed", "cancelled".
const char* calib_state_name(CalibState s);

/// What the job plays its drives through: the engine (Engine::play_start, scan_stop) or, in
/// tests, a fake that fills the sensor record from a simulated piezo.
class CalibPlayer {
 public:
  virtual ~CalibPlayer() = default;
  /// Hands the drive over (Engine::play_start's contract); refused: nothing plays.
  virtual Result<bool> start(std::shared_ptr<engine::PlayBuffer> play) = 0;
  /// Ends a play in progress (Engine::scan_stop): its outcome becomes kStopped.
  virtual void stop() = 0;
};

/// One axis of a run: which, its sequence, and where the other axis is held meanwhile.
struct CalibAxisPlan {
  int axis = 0;               ///< 0 X, 1 Y
  CalibSequence sequence;     ///< the drive of this axis
  double other_hold_V = 0.0;  ///< the other axis's drive throughout (its park value)
};

/// Everything a run needs, validated by calibrate.run before the job starts.
struct CalibPlan {
  std::string profile;              ///< the saved profile's name
  std::vector<CalibAxisPlan> axes;  ///< in play order
  config::ModelProfile base;        ///< the model in use: the axes not calibrated keep theirs
  CalibIdentifyOptions identify;    ///< its should_stop is the job's
  double sample_rate_hz = 0.0;      ///< the engine's
  /// The longest a play may take beyond its own length before the job gives up (the ramps to
  /// the first sample and to park, the input latency, a stalled machine).
  double play_margin_s = 30.0;
  double poll_s = 0.02;  ///< how often the job looks at a play's outcome and the cancel flag

  std::size_t samples() const;  ///< samples played in all
  double duration_s() const;    ///< the plays' length in all, s
};

/// Saves the identified profile under the plan's name; an error fails the run. `stop` turns
/// true when the run is cancelled meanwhile (the save must then not happen).
using CalibSave = std::function<Result<bool>(
    const std::string& name, const config::ModelProfile& profile, const std::atomic<bool>& stop)>;

/// The one calibration run that may exist. calibrate.run (the request worker) starts it; the
/// run plays and fits on a thread of its own; the control path (calibrate.status,
/// calibrate.cancel, status.get on the API thread) reads and cancels it. The mutex guards
/// only the status record and is never held while the job waits, plays or fits.
class CalibJob {
 public:
  explicit CalibJob(std::shared_ptr<CalibPlayer> player) : player_(std::move(player)) {}
  ~CalibJob();  ///< cancels a run in progress and joins its thread
  CalibJob(const CalibJob&) = delete;
  CalibJob& operator=(const CalibJob&) = delete;

  /// Starts the run on its thread; false (nothing changes) when one runs.
  bool begin(CalibPlan plan, CalibSave save);
  /// True from begin() until the run's thread has finished.
  bool busy() const { return busy_.load(std::memory_order_acquire); }
  /// Asks the run to stop: a play in progress is stopped (CalibPlayer::stop), a fit at its next
  /// iteration; false when none runs.
  bool cancel();

  /// calibrate.status: {state, profile, axis, stage, progress, elapsed_s, duration_s, error,
  /// result}.
  nlohmann::json status() const;
  /// status.get's compact form: {state, progress}.
  nlohmann::json brief() const;

 private:
  void run(CalibPlan plan, CalibSave save);
  Result<std::vector<double>> play(const CalibAxisPlan& a, const CalibPlan& plan,
                                   std::size_t played_before);
  void finish(CalibState s, const std::string& error = {});
  double progress_locked() const;

  std::shared_ptr<CalibPlayer> player_;
  std::thread thread_;
  std::atomic<bool> busy_{false};
  std::atomic<bool> cancel_{false};

  mutable std::mutex mu_;  // guards the members below; held for a copy or an update only
  CalibState state_ = CalibState::kIdle;
  std::string profile_, error_, stage_;
  int axis_ = -1;
  std::shared_ptr<engine::PlayBuffer> playing_;  // the play in progress (its atomics)
  std::size_t played_before_ = 0, samples_ = 0;  // samples of the plays before it, and in all
  int axes_ = 0, identified_ = 0;
  double duration_s_ = 0.0;
  std::chrono::steady_clock::time_point started_{}, ended_{};
  nlohmann::json result_ = nullptr;
};

}  // namespace spmscan::api
