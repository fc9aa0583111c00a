// test_frame_correction.cpp: the compulsory correction between frames (correction.max_error_nm):
// it runs at frame boundaries only, when the open minor loops' error estimate exceeds the
// threshold, and never with the threshold off.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

#include "sim_scan.hpp"

namespace spmscan::engine_test {
namespace {

struct Moving {
  std::vector<engine::Snapshot> snaps;
  std::vector<std::uint64_t> boundaries;  // first sample of every frame after the first
};

// A scan whose window moves (centre and size) at every frame: the turning points of the old
// window stay open in the minor-loop memory.
SimScan moving_window_scan(double max_error_nm, Moving* m) {
  engine::Settings a = sim_settings();
  a.trajectory.frame.lines = 4;
  a.trajectory.frame.line_rate_hz = 5.0;
  a.correction.settle_s = 0.01;
  a.correction_max_error_nm = max_error_nm;
  engine::Settings b = a;
  b.window.centre_x_nm = 450.0;
  b.window.centre_y_nm = 500.0;
  b.window.size_x_nm = 300.0;
  b.window.size_y_nm = 300.0;
  m->snaps.push_back(sim_snapshot(a));
  m->snaps.push_back(sim_snapshot(b));
  std::uint64_t frame = 0;
  return run_sim_scan(m->snaps[0], sim_piezo(nlohmann::json::object()), 6,
                      [&](engine::Renderer& r) -> const engine::Snapshot* {
                        if (r.status().frame == frame) return nullptr;
                        frame = r.status().frame;
                        m->boundaries.push_back(r.status().samples);
                        return &m->snaps[frame % 2];
                      });
}

TEST(FrameCorrection, RunsBetweenFramesOnlyWhenTheEstimateExceedsTheThreshold) {
  Moving m;
  const SimScan s = moving_window_scan(1.0, &m);
  std::cout << "corrections " << s.status.frame_corrections << ", last estimate "
            << s.status.correction_estimate_nm << " nm\n";
  // The scan's first correction (scan.start) plus at least one between frames.
  ASSERT_GE(s.starts.size(), 2u);
  EXPECT_EQ(s.starts.front(), 0u);
  // The last frame's end may start one more, after the scan loop stopped rendering.
  EXPECT_GE(s.status.frame_corrections, s.starts.size() - 1);
  EXPECT_LE(s.status.frame_corrections, s.starts.size());
  for (std::size_t k = 1; k < s.starts.size(); ++k) {
    EXPECT_NE(std::find(m.boundaries.begin(), m.boundaries.end(), s.starts[k]), m.boundaries.end())
        << "correction " << k << " began at sample " << s.starts[k] << ", not a frame boundary";
  }
  m.boundaries.push_back(s.status.samples);  // the last frame's end
  EXPECT_NE(std::find(m.boundaries.begin(), m.boundaries.end(), s.status.frame_correction_sample),
            m.boundaries.end());
  EXPECT_GT(s.status.correction_estimate_nm, 0.0);
}

TEST(FrameCorrection, ThresholdOffNeverCorrects) {
  Moving m;
  const SimScan s = moving_window_scan(0.0, &m);
  EXPECT_EQ(s.starts.size(), 1u);  // scan.start's only
  EXPECT_EQ(s.status.frame_corrections, 0u);
  EXPECT_GT(s.status.correction_estimate_nm, 1.0);  // it would have, with the threshold above
}

}  // namespace
}  // namespace spmscan::engine_test
