// test_scan_accuracy.cpp: a compensated raster follows its intended lines on the simulated piezo;
// an uncompensated one does not.
#include <iostream>

#include "daemon_fixture.hpp"
#include "frame_geometry.hpp"

namespace spmscan::e2e {
namespace {

using ScanAccuracyTest = DaemonTest;

// One frame of a large window (1400 nm of the sim's ±955 nm) at a slow line rate, judged by the
// sim's true displacement against the targets computed here from the frame parameters.
//
// Thresholds from the physics: at 2 Hz the forward tip speed is ≈ 6 µm/s, so the 1 kHz,
// ζ = 0.2 mechanics lag by 2ζ/ω ≈ 64 µs ≈ 0.4 nm, and the ringing after a turn decays by e^−14
// within the 70 nm overscan; what is left is the model's mismatch with the sim's Preisach
// hysteresis and creep. Session 1's offline bench measured 0.2–0.4 % of the window on a
// full-range raster with this loop; through the daemon this frame measures 1.45 % (the gap is
// open: approach, the short 12-line frame and the 20 kHz rate differ from the bench); issue 12
// session 7 measured it again at 1.453 %: 1.8 % keeps a margin for noise and fails a compensator
// that is off by a fraction of the loop's width. Driving the linear gain
// instead leaves the hysteresis itself, a loop ≈ 11 % of the range wide, whose half-width is
// several per cent of the window at mid-range: at least three times the compensated error.
TEST_F(ScanAccuracyTest, CompensatedRasterFollowsTheIntendedLinesAndUncompensatedDoesNot) {
  ASSERT_TRUE(start());
  const json frame{{"centre_x_nm", 0},  {"centre_y_nm", 0},  {"size_x_nm", 1400},
                   {"size_y_nm", 1400}, {"angle_deg", 0},    {"pixels_per_line", 64},
                   {"lines", 12},       {"line_rate_hz", 2}, {"backward_speed_ratio", 1},
                   {"overscan", 0.05}};
  ASSERT_FALSE(ok("scan.frame.set", frame).is_null());
  const json applied = ok("scan.frame.get");
  ASSERT_TRUE(applied.is_object());

  ASSERT_FALSE(scan_frames(1, 40s).is_null());
  ASSERT_FALSE(ok("scan.stop").is_null());
  const json idle = wait_state("idle", 20s);
  ASSERT_TRUE(idle.is_object());
  const std::uint64_t split = idle.at("samples").get<std::uint64_t>();

  ASSERT_FALSE(ok("model.set", {{"hce_enabled", false}}).is_null());
  ASSERT_FALSE(wait_status([](const json& s) { return number(s, "/hce/blend") == 0.0; }, 20s,
                           "HCE cross-faded off")
                   .is_null());
  ASSERT_FALSE(scan_frames(1, 40s).is_null());
  ASSERT_EQ(stop(), 0);

  RecordLog log;
  std::string error;
  ASSERT_TRUE(read_record_log(record_path(), &log, &error)) << error;
  ASSERT_TRUE(log.header.flags & record_format::kHasTruePosition);
  ASSERT_EQ(log.header.sample_rate_hz, kSampleRateHz);
  const auto frames = complete_frames(log.records);
  const FrameSpan* comp = nullptr;
  const FrameSpan* lin = nullptr;
  for (const auto& f : frames) {
    if (!comp && log.records[f.end - 1].sample < split) comp = &f;
    if (!lin && log.records[f.begin].sample > split) lin = &f;
  }
  ASSERT_NE(comp, nullptr) << "no complete compensated frame in " << frames.size();
  ASSERT_NE(lin, nullptr) << "no complete uncompensated frame in " << frames.size();

  const FrameModel m = frame_model(applied, kSampleRateHz);
  double rms[2] = {};
  const FrameSpan* spans[2] = {comp, lin};
  for (int k = 0; k < 2; ++k) {
    const FrameSpan& f = *spans[k];
    ASSERT_TRUE(contiguous(log.records, f.begin, f.end)) << "samples missing in frame " << k;
    const Intended in = intended(m, log.records, f);
    ASSERT_EQ(in.tag_mismatches, 0u) << "the recorded tags are not the raster's, frame " << k;
    // The engine's own targets are the window's map of the same raster.
    double worst = 0.0;
    for (std::size_t i = f.begin; i < f.end; ++i) {
      const AxisNm t = in.target[i - f.begin];
      worst = std::max({worst, std::abs(log.records[i].target_x_nm - t.x),
                        std::abs(log.records[i].target_y_nm - t.y)});
    }
    EXPECT_LT(worst, 1e-6 * m.window.size_x_nm) << "recorded targets off the window, frame " << k;
    rms[k] = rms_image_error(log.records, f, in);
  }
  const double size = m.window.size_x_nm;
  std::cout << "compensated RMS " << rms[0] << " nm (" << 100 * rms[0] / size
            << " % of the window), uncompensated " << rms[1] << " nm (" << 100 * rms[1] / size
            << " %), ratio " << rms[1] / rms[0] << "\n";
  EXPECT_LT(rms[0], 0.018 * size);
  EXPECT_GT(rms[1], 3.0 * rms[0]);
}

}  // namespace
}  // namespace spmscan::e2e
