// test_creep_accuracy.cpp: through spmscand on the sim driver with its creep on, the creep
// feed-forward of the model profile makes the raster follow its lines more closely, judged by
// the recorded TRUE positions (issue 12 §2).
#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include "daemon_fixture.hpp"
#include "frame_geometry.hpp"

namespace spmscan::e2e {
namespace {

using CreepAccuracyTest = DaemonTest;

// RMS image error (nm) of the first complete frame whose samples lie in [from, to).
double frame_rms(const RecordLog& log, const FrameModel& m, std::uint64_t from, std::uint64_t to) {
  for (const auto& f : complete_frames(log.records)) {
    if (log.records[f.begin].sample < from || log.records[f.end - 1].sample >= to) continue;
    EXPECT_TRUE(contiguous(log.records, f.begin, f.end));
    const Intended in = intended(m, log.records, f);
    EXPECT_EQ(in.tag_mismatches, 0u);
    return rms_image_error(log.records, f, in);
  }
  ADD_FAILURE() << "no complete frame in [" << from << ", " << to << ")";
  return 0.0;
}

// The offset window (477 nm at +572, +572 nm), 12 lines at 2 Hz; first without the
// creep feed-forward, then with the sim's nominal law (γ = 0.015/decade, t0 = 0.1 s). Offline
// (tests/engine/test_creep_feedforward.cpp, 10 kHz, 16 lines, from rest) the window measures
// 54.8 → 30.6 nm RMS; here the second scan also carries the first one's history.
TEST_F(CreepAccuracyTest, CreepFeedForwardReducesTheTrueResidualOfACreepingSim) {
  json cfg = config();
  cfg["driver"]["options"]["piezo"] = {{"creep", true}};
  ASSERT_TRUE(start(cfg));
  const json frame{{"centre_x_nm", 572}, {"centre_y_nm", 572}, {"size_x_nm", 477},
                   {"size_y_nm", 477},   {"angle_deg", 0},     {"pixels_per_line", 64},
                   {"lines", 12},        {"line_rate_hz", 2},  {"backward_speed_ratio", 1},
                   {"overscan", 0.05}};
  ASSERT_FALSE(ok("scan.frame.set", frame).is_null());
  const json applied = ok("scan.frame.get");
  ASSERT_FALSE(scan_frames(1, 40s).is_null());
  ASSERT_FALSE(ok("scan.stop").is_null());
  const json idle = wait_state("idle", 20s);
  ASSERT_TRUE(idle.is_object());
  const std::uint64_t split = idle.at("samples").get<std::uint64_t>();
  const json law{{"law", "log"}, {"gamma_per_decade", 0.015}, {"t0_s", 0.1}, {"horizon_s", 3600}};
  ASSERT_FALSE(ok("model.set", {{"creep", {{"x", law}, {"y", law}}}}).is_null());
  ASSERT_FALSE(scan_frames(1, 40s).is_null());
  const json st = ok("status.get");
  ASSERT_EQ(stop(), 0);
  EXPECT_NE(st["hce"]["creep_nm"]["x"].get<double>(), 0.0) << st.dump();

  RecordLog log;
  std::string error;
  ASSERT_TRUE(read_record_log(record_path(), &log, &error)) << error;
  const FrameModel m = frame_model(applied, kSampleRateHz);
  const double off = frame_rms(log, m, 0, split);
  const double on = frame_rms(log, m, split, ~0ull);
  std::cout << "true RMS, creep feed-forward off " << off << " nm (" << 100 * off / 477
            << " %), on " << on << " nm (" << 100 * on / 477 << " %)\n";
  EXPECT_LT(on, off / 1.15);  // measured 39.3 → 31.5 nm (1.25×) at the e2e 20 kHz
}

// Per complete frame in [from, to): the RMS and the mean of true − intended on image samples.
struct FrameError {
  double rms = 0.0;
  AxisNm mean{};
};

std::vector<FrameError> frame_errors(const RecordLog& log, const FrameModel& m, std::uint64_t from,
                                     std::uint64_t to) {
  std::vector<FrameError> out;
  for (const auto& f : complete_frames(log.records)) {
    if (log.records[f.begin].sample < from || log.records[f.end - 1].sample >= to) continue;
    EXPECT_TRUE(contiguous(log.records, f.begin, f.end));
    const Intended in = intended(m, log.records, f);
    EXPECT_EQ(in.tag_mismatches, 0u);
    FrameError e;
    e.rms = rms_image_error(log.records, f, in);
    std::size_t n = 0;
    for (std::size_t i = f.begin; i < f.end; ++i) {
      if (!(log.records[i].flags & RasterFlag::kImage)) continue;
      e.mean.x += log.records[i].true_x_nm - in.target[i - f.begin].x;
      e.mean.y += log.records[i].true_y_nm - in.target[i - f.begin].y;
      ++n;
    }
    e.mean = {e.mean.x / static_cast<double>(n), e.mean.y / static_cast<double>(n)};
    out.push_back(e);
  }
  return out;
}

double growth(const std::vector<FrameError>& e, std::size_t from, std::size_t to) {
  return std::max(std::abs(e.at(to - 1).mean.x - e.at(from - 1).mean.x),
                  std::abs(e.at(to - 1).mean.y - e.at(from - 1).mean.y));
}

// The same window with the sim's creep and drift (0.05 nm/s) on and the creep feed-forward in
// use, ten frames each: first with the sensor's drift estimate off (the baseline), then on.
// Judged from the TRUE positions: off, the window's mean error walks with the drift; on, it
// stays where the estimate's reference frame had it.
TEST_F(CreepAccuracyTest, SensorDriftEstimateHoldsTheResidualFromFrameToFrame) {
  json cfg = config();
  cfg["driver"]["options"]["piezo"] = {{"creep", true}, {"drift", true}};
  ASSERT_TRUE(start(cfg));
  const json frame{{"centre_x_nm", 572}, {"centre_y_nm", 572}, {"size_x_nm", 477},
                   {"size_y_nm", 477},   {"angle_deg", 0},     {"pixels_per_line", 64},
                   {"lines", 12},        {"line_rate_hz", 2},  {"backward_speed_ratio", 1},
                   {"overscan", 0.05}};
  ASSERT_FALSE(ok("scan.frame.set", frame).is_null());
  const json applied = ok("scan.frame.get");
  const json law{{"law", "log"}, {"gamma_per_decade", 0.015}, {"t0_s", 0.1}, {"horizon_s", 3600}};
  ASSERT_FALSE(ok("model.set", {{"creep", {{"x", law}, {"y", law}}}}).is_null());
  ASSERT_FALSE(ok("drift.set", {{"sensor", {{"enabled", false}}}}).is_null());
  ASSERT_FALSE(scan_frames(10, 240s).is_null());
  ASSERT_FALSE(ok("scan.stop").is_null());
  const json idle = wait_state("idle", 20s);
  ASSERT_TRUE(idle.is_object());
  EXPECT_FALSE(idle["drift"]["sensor_estimate"]["on"].get<bool>()) << idle["drift"].dump();
  const std::uint64_t split = idle.at("samples").get<std::uint64_t>();
  ASSERT_FALSE(ok("drift.set", {{"sensor", {{"enabled", true}}}}).is_null());
  ASSERT_FALSE(scan_frames(10, 240s).is_null());
  const json st = ok("status.get");
  ASSERT_EQ(stop(), 0);
  EXPECT_TRUE(st["drift"]["sensor_estimate"]["on"].get<bool>()) << st["drift"].dump();
  EXPECT_GE(st["drift"]["sensor_estimate"]["frames"].get<int>(), 6) << st["drift"].dump();

  RecordLog log;
  std::string error;
  ASSERT_TRUE(read_record_log(record_path(), &log, &error)) << error;
  const FrameModel m = frame_model(applied, kSampleRateHz);
  const auto off = frame_errors(log, m, 0, split);
  const auto on = frame_errors(log, m, split, ~0ull);
  ASSERT_GE(off.size(), 10u);
  ASSERT_GE(on.size(), 10u);
  for (std::size_t k : {1u, 3u, 9u}) {
    std::cout << "frame " << k + 1 << ": estimate off RMS " << off[k].rms << " nm ("
              << 100 * off[k].rms / 477 << " %), mean " << off[k].mean.x << ", " << off[k].mean.y
              << " nm; on RMS " << on[k].rms << " nm (" << 100 * on[k].rms / 477 << " %), mean "
              << on[k].mean.x << ", " << on[k].mean.y << " nm\n";
  }
  std::cout << "mean growth 2 → 10: off " << growth(off, 2, 10) << " nm, on " << growth(on, 2, 10)
            << " nm; 4 → 10: off " << growth(off, 4, 10) << " nm, on " << growth(on, 4, 10)
            << " nm; sensor component " << st["drift"]["components"]["sensor"].dump() << "\n";
  // Measured (20 kHz, this VM): mean growth 2 → 10 off 3.35 nm, on 0.09 nm; RMS off 32.4 →
  // 36.8 nm, on 37.7 → 37.7 nm (the second scan starts where the first one's drift left it:
  // the estimate holds the residual from its reference frame on, it does not undo the past).
  EXPECT_GT(growth(off, 2, 10), 1.5);  // 0.05 nm/s × 8 frames × ≈ 6.6 s ≈ 2.6 nm
  EXPECT_LT(growth(on, 2, 10), 0.2 * growth(off, 2, 10));
  EXPECT_GT(off[9].rms, 1.05 * off[1].rms);  // uncompensated drift: the residual grows…
  EXPECT_LT(on[9].rms, 1.02 * on[1].rms);    // …and with the estimate it does not
}

}  // namespace
}  // namespace spmscan::e2e
