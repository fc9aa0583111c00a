// calib_sim_player.hpp: a CalibPlayer for tests — plays the drive into two simulated piezos and
// fills the sensor record from their sensor readings (what an instrument reads), on a thread.
#pragma once

#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>

#include "api/calibrate_job.hpp"
#include "sim/piezo.hpp"

namespace spmscan::service_test {

class SimPlayer : public api::CalibPlayer {
 public:
  /// Piezos at `rate` Hz with 0.5 nm of sensor noise, at rest at 0 V; `pace` samples per ms
  /// (0: as fast as it can).
  explicit SimPlayer(double rate, double pace = 0.0) : pace_(pace) {
    PiezoConfig c;
    c.sample_rate_Hz = rate;
    c.noise.sigma_nm = 0.5;
    for (auto& p : piezo_) {
      p = std::make_unique<SimPiezo>(SimPiezo::make(c).value());
      p->reset(0);
    }
  }
  ~SimPlayer() override { join(); }

  Result<bool> start(std::shared_ptr<engine::PlayBuffer> play) override {
    starts.fetch_add(1);
    if (refuse) return ParamError{"play", "refused", "a play", "the test's player refuses", {}};
    join();
    stop_.store(false);
    thread_ = std::thread([this, play] { run(*play); });
    return true;
  }
  void stop() override {
    stops.fetch_add(1);
    stop_.store(true);
  }

  std::atomic<int> starts{0}, stops{0};
  bool refuse = false;                                      ///< start() refuses
  engine::PlayOutcome ending = engine::PlayOutcome::kDone;  ///< how a whole play ends

 private:
  void join() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  void run(engine::PlayBuffer& b) {
    b.outcome.store(engine::PlayOutcome::kRunning);
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < b.size(); ++k) {
      if (stop_.load()) {
        b.outcome.store(engine::PlayOutcome::kStopped);
        return;
      }
      piezo_[0]->step(b.x_V[k]);
      piezo_[1]->step(b.y_V[k]);
      b.sensor_x_nm[k] = piezo_[0]->sensor();
      b.sensor_y_nm[k] = piezo_[1]->sensor();
      b.played.store(k + 1, std::memory_order_relaxed);
      b.captured.store(k + 1, std::memory_order_relaxed);
      if (pace_ > 0 && k % 100 == 0) {
        std::this_thread::sleep_until(
            t0 + std::chrono::microseconds(static_cast<long>(1000.0 * k / pace_)));
      }
    }
    b.outcome.store(ending, std::memory_order_release);
  }

  double pace_;
  std::unique_ptr<SimPiezo> piezo_[2];
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace spmscan::service_test
