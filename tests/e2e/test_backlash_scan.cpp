// test_backlash_scan.cpp: the daemon scans a play-dominated sim piezo with a backlash_gain
// profile identified by model.fit — judged by the sim's true displacement (issue 11, done-when).
#include <algorithm>
#include <fstream>
#include <iostream>

#include "daemon_fixture.hpp"
#include "frame_geometry.hpp"
#include "sim/piezo.hpp"

namespace spmscan::e2e {
namespace {

using BacklashScanTest = DaemonTest;

// A Prandtl–Ishlinskii play bank five times the sim's own Preisach part (±955 nm): a linear part,
// three plays near 80 V adding steep sides and three near 260 V taking them away, so that the
// major loop over ±300 V is near a backlash with gain (2020:47) of split ≈ 40 V — as
// tests/fit/test_family_compensation.cpp's scanner, here through the daemon.
PlayConfig play_bank() {
  const double s = 5.0, k = 4.0 / 3.0;
  return {{0.0, 65.0, 80.0, 95.0, 245.0, 260.0, 275.0},
          {s, s * k, s * k, s * k, -s * k, -s * k, -s * k}};
}

// Identification data from the same sim model, quasi-static (as a slow calibration sweep):
// three cycles of a ±300 V triangle from negative saturation, written as a CSV of drive and
// true displacement.
void write_identification(const fs::path& csv) {
  PiezoConfig c;
  c.play = play_bank();
  c.mechanics.order = 0;
  c.creep.enabled = false;
  c.drift.enabled = false;
  c.noise.enabled = false;
  SimPiezo sim = SimPiezo::make(c).value();
  sim.reset(-1);
  std::ofstream f(csv);
  f << "drive_V,displacement_nm\n";
  f.precision(10);
  const int n = 600;
  for (int l = 0; l < 6; ++l) {
    for (int i = 0; i < n; ++i) {
      const double u = static_cast<double>(i) / n;
      const double v = l % 2 == 0 ? -300.0 + 600.0 * u : 300.0 - 600.0 * u;
      f << v << "," << sim.step(v) << "\n";
    }
  }
}

TEST_F(BacklashScanTest, BacklashGainProfileCompensatesAPlayDominatedScanner) {
  json cfg = config();
  const PlayConfig play = play_bank();
  cfg["driver"]["options"]["piezo"] = {
      {"play", {{"thresholds_V", play.thresholds_V}, {"weights_nm_per_V", play.weights_nm_per_V}}}};
  ASSERT_TRUE(start(cfg));
  write_identification(state_dir() / "data" / "sweep.csv");

  // model.fit of a backlash_gain on each axis (the sim's axes are alike), applied.
  for (const char* axis : {"x", "y"}) {
    const json fit =
        ok("model.fit",
           {{"axis", axis}, {"family", "backlash_gain"}, {"csv", "sweep.csv"}, {"apply", true}});
    ASSERT_TRUE(fit.is_object());
    ASSERT_EQ(fit["applied"], true);
    std::cout << "[measured] fitted " << axis << ": " << fit["loop"].dump() << ", <δ> "
              << fit["errors"]["mean_rel_percent"] << " %\n";
  }
  ASSERT_FALSE(ok("model.profiles", {{"action", "save"}, {"name", "play"}}).is_null());
  const json model = ok("model.get");
  ASSERT_EQ(model["x"]["family"], "backlash_gain");
  const double by = std::min(model["x"]["by"].get<double>(), model["y"]["by"].get<double>());

  // A window over ±55 % of the loop's range, slow lines (2 Hz), 12 lines a frame.
  const double size = 1.1 * by;
  const json frame{{"centre_x_nm", 0},  {"centre_y_nm", 0},  {"size_x_nm", size},
                   {"size_y_nm", size}, {"angle_deg", 0},    {"pixels_per_line", 64},
                   {"lines", 12},       {"line_rate_hz", 2}, {"backward_speed_ratio", 1},
                   {"overscan", 0.05}};
  ASSERT_FALSE(ok("scan.frame.set", frame).is_null());
  const json applied = ok("scan.frame.get");

  // Three frames: congruent minor loops (Masing: a play keeps its dead band), the 1995 scaled
  // law, and the linear gain (HCE off); the sample index at each stop splits the record.
  const json laws[2] = {{{"law", "congruent"}}, {{"law", "scaled"}, {"p", 1.0}}};
  std::uint64_t split[3] = {};
  for (int k = 0; k < 3; ++k) {
    if (k < 2) {
      ASSERT_FALSE(ok("model.set", {{"minor_loops", {{"x", laws[k]}, {"y", laws[k]}}}}).is_null());
    } else {
      ASSERT_FALSE(ok("model.set", {{"hce_enabled", false}}).is_null());
      ASSERT_FALSE(wait_status([](const json& s) { return number(s, "/hce/blend") == 0.0; }, 20s,
                               "HCE cross-faded off")
                       .is_null());
    }
    ASSERT_FALSE(scan_frames(1, 60s).is_null());
    ASSERT_FALSE(ok("scan.stop").is_null());
    const json idle = wait_state("idle", 20s);
    ASSERT_TRUE(idle.is_object());
    split[k] = idle.at("samples").get<std::uint64_t>();
  }
  ASSERT_EQ(stop(), 0);

  RecordLog log;
  std::string error;
  ASSERT_TRUE(read_record_log(record_path(), &log, &error)) << error;
  ASSERT_TRUE(log.header.flags & record_format::kHasTruePosition);
  const auto frames = complete_frames(log.records);
  const FrameSpan* span[3] = {};
  for (const auto& f : frames) {
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t lo = k == 0 ? 0 : split[k - 1];
      if (!span[k] && log.records[f.begin].sample > lo && log.records[f.end - 1].sample < split[k])
        span[k] = &f;
    }
  }
  const FrameModel m = frame_model(applied, kSampleRateHz);
  double rms[3] = {};
  for (int k = 0; k < 3; ++k) {
    ASSERT_NE(span[k], nullptr) << "no complete frame " << k << " of " << frames.size();
    ASSERT_TRUE(contiguous(log.records, span[k]->begin, span[k]->end));
    const Intended in = intended(m, log.records, *span[k]);
    ASSERT_EQ(in.tag_mismatches, 0u);
    rms[k] = rms_image_error(log.records, *span[k], in);
  }
  std::cout << "[measured] play-dominated scanner, window " << size
            << " nm: true-displacement RMS — backlash_gain congruent " << rms[0] << " nm ("
            << 100 * rms[0] / size << " %), scaled " << rms[1] << " nm (" << 100 * rms[1] / size
            << " %), linear gain " << rms[2] << " nm (" << 100 * rms[2] / size << " %)\n";
  // The compensated scan is clearly better than the uncompensated one, and the congruent law
  // — a play keeps its dead band at every amplitude — better than the 1995 scaling.
  EXPECT_LT(rms[0] * 3.0, rms[2]);
  EXPECT_LT(rms[0], rms[1]);
}

}  // namespace
}  // namespace spmscan::e2e
