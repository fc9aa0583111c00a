// play.hpp: a precomputed X/Y drive played through the driver sample by sample (the calibration
// run), with the displacement sensor captured per sample — the hand-over between the API side and
// the RT thread.
#pragma once

#include <atomic>
#include <cstdint>
#include <vector>

#include "model/result.hpp"

namespace spmscan::engine {

struct Limits;  // engine/settings.hpp

/// How a play ended (or that it has not).
enum class PlayOutcome : std::uint8_t {
  kPending,  ///< handed to the engine, not started by the RT thread yet
  kRunning,  ///< the RT thread is ramping to the first sample or playing
  kDone,     ///< every sample played and every sensor row of it captured (or the latency passed)
  kStopped,  ///< scan.stop (calibrate.cancel) ended it: ramped to park
  kFault,    ///< a fault latched during it (emergency stop, driver fault, limit): parked
};
/// "pending", "running", "done", "stopped", "fault".
const char* play_outcome_name(PlayOutcome o);

/// A drive to play and the sensor record it fills. Built and sized by a non-RT thread before
/// Engine::play_start(); from then on the RT thread only reads x_V/y_V and writes sensor_*[k] for
/// k < size(), and the owner reads the captures once outcome is no longer pending or running
/// (acquire). The engine keeps its own reference until the RT thread has let go of it, so the
/// RT thread never frees it. Z stays at its park value (the retracted position) throughout.
struct PlayBuffer {
  std::vector<double> x_V, y_V;                  ///< drive per sample, V (same length)
  std::vector<double> sensor_x_nm, sensor_y_nm;  ///< the sensor per sample; NaN where none came
  std::atomic<std::uint64_t> played{0};          ///< samples of x_V/y_V output so far
  std::atomic<std::uint64_t> captured{0};        ///< sensor rows stored so far
  std::atomic<PlayOutcome> outcome{PlayOutcome::kPending};

  std::size_t size() const { return x_V.size(); }  ///< samples to play
};

/// The drive's check (non-RT, changes nothing): x_V non-empty, y_V as long, every value finite
/// and within the X/Y channel limits, every step within the slew rule (slew_step_V), outcome
/// still pending. The error names "play.x_V[k]" with the value and the allowed range.
Result<bool> check_play(const PlayBuffer& p, const Limits& limits, double sample_rate_hz);
/// Sizes sensor_x/y_nm to size(), NaN-filled, and zeroes played and captured (non-RT).
void prepare_play(PlayBuffer& p);

}  // namespace spmscan::engine
