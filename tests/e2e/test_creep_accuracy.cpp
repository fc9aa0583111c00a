// test_creep_accuracy.cpp: through spmscand on the sim driver with its creep on, the creep
// feed-forward of the model profile makes the raster follow its lines more closely, judged by
// the recorded TRUE positions (issue 12 §2).
#include <iostream>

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

}  // namespace
}  // namespace spmscan::e2e
