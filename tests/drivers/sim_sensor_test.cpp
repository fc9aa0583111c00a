// sim_sensor_test.cpp: the sim's displacement sensor against its true position — offset and
// noise statistics, first-order bandwidth, seeded determinism — and its input rows, tagged with
// the output sample index.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "drivers/sim_driver.hpp"
#include "sensor_rig.hpp"

namespace spmscan {
namespace {

using nlohmann::json;
using test::HeldBlock;

constexpr double kRate = 1e5;

// The block was output (kUnderrun too: a slow test machine lets the emulated FIFO run dry).
bool output(DriverCode c) {
  return c == DriverCode::kOk || c == DriverCode::kUnderrun;
}

// A sim without mechanics (the true position is constant under a constant drive), and a sensor.
std::unique_ptr<SimDriver> sim(const json& sensor) {
  auto d = std::make_unique<SimDriver>();
  const json o = {{"fifo_samples", 1 << 18}, {"piezo", {{"mechanics", false}}}, {"sensor", sensor}};
  const auto info = d->configure(o, kRate);
  EXPECT_TRUE(info.ok()) << info.error().message();
  EXPECT_EQ(d->activate(), DriverCode::kOk) << d->last_error();
  return d;
}

TEST(SimSensor, DeclaresItsInputsSensorTruthAndReadBack) {
  SimDriver d;
  const auto info = d.configure(json::object(), kRate);
  ASSERT_TRUE(info.ok());
  ASSERT_EQ(info->inputs.size(), 2u);
  EXPECT_EQ(info->inputs[0].name, "sensor_x");
  EXPECT_EQ(info->inputs[1].name, "sensor_y");
  EXPECT_EQ(info->inputs[0].unit, "nm");
  EXPECT_TRUE(info->has_position_sensor);
  EXPECT_EQ(info->sensor_input_x, 0);
  EXPECT_EQ(info->sensor_input_y, 1);
  EXPECT_TRUE(info->has_true_position);
  EXPECT_TRUE(info->can_read_back);
  EXPECT_EQ(info->input_latency_samples, 0u);
}

// Offset and RMS noise of sensor − truth over 100 000 samples of a constant drive.
TEST(SimSensor, OffsetAndNoiseMatchTheOptionsAgainstTheTruePosition) {
  auto d = sim({{"noise_nm_rms", 2.0}, {"offset_nm", 5.0}, {"bandwidth_hz", 1e8}, {"seed", 7}});
  test::InputReader in(*d, 1000);
  double sum = 0, sum2 = 0;
  std::size_t n = 0;
  for (int b = 0; b < 101; ++b) {
    HeldBlock blk(static_cast<std::uint64_t>(b) * 1000, 1000, kRate, 50.0, -30.0);
    ASSERT_TRUE(output(d->write(blk.block)));
    double tx = 0, ty = 0;
    ASSERT_TRUE(d->true_position(&tx, &ty));
    ASSERT_EQ(in.read(), 1000u);
    if (b == 0) continue;  // the drive's first step
    for (std::size_t r = 0; r < 1000; ++r) {
      for (double e : {in.value(r, 0) - tx, in.value(r, 1) - ty}) {
        sum += e;
        sum2 += e * e;
        ++n;
      }
    }
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 5.0, 0.05);  // σ/√n = 0.0045 nm
  EXPECT_NEAR(sd, 2.0, 0.06);    // 3 %, the estimate's spread is 0.16 %
  double sx = 0, sy = 0;
  ASSERT_TRUE(d->sensor_position(&sx, &sy));
  EXPECT_EQ(sx, in.value(999, 0));  // the latest reading
  EXPECT_EQ(sy, in.value(999, 1));
}

// A step of the truth: the reading rises as 1 − exp(−2π f_c t), a first-order sensor.
TEST(SimSensor, FollowsAStepWithItsFirstOrderBandwidth) {
  constexpr double kFc = 100.0;
  auto d = sim({{"noise_nm_rms", 0.0}, {"bandwidth_hz", kFc}});
  test::InputReader in(*d, 10000);
  HeldBlock rest(0, 1000, kRate, 0.0, 0.0);
  ASSERT_TRUE(output(d->write(rest.block)));
  ASSERT_EQ(in.read(), 1000u);
  double t0 = 0, ty = 0;
  ASSERT_TRUE(d->true_position(&t0, &ty));
  const double before = in.value(999, 0);
  HeldBlock step(1000, 10000, kRate, 100.0, 0.0);
  ASSERT_TRUE(output(d->write(step.block)));
  ASSERT_EQ(in.read(), 10000u);
  double t1 = 0;
  ASSERT_TRUE(d->true_position(&t1, &ty));
  ASSERT_GT(t1 - t0, 100.0);  // the step moved the truth
  const auto fraction = [&](std::size_t k) { return (in.value(k, 0) - before) / (t1 - before); };
  const auto tau = static_cast<std::size_t>(std::lround(kRate / (2 * M_PI * kFc)));  // 159
  EXPECT_NEAR(fraction(tau - 1), 1.0 - std::exp(-1.0), 0.01);
  EXPECT_LT(fraction(tau / 4), 0.3);  // not yet there: the sensor lags the truth
  EXPECT_GT(fraction(5 * tau), 0.99);
  EXPECT_NEAR(fraction(9999), 1.0, 1e-9);
}

// The noise is a function of (seed, sample index): the same rows whatever the block split, other
// rows with another seed.
TEST(SimSensor, NoiseIsSeededAndIndependentOfTheBlockSplit) {
  const json s = {{"noise_nm_rms", 1.0}, {"seed", 3}};
  auto a = sim(s), b = sim(s);
  auto c = sim({{"noise_nm_rms", 1.0}, {"seed", 4}});
  test::InputReader ra(*a, 4000), rb(*b, 4000), rc(*c, 4000);
  HeldBlock whole(0, 4000, kRate, 20.0, 10.0);
  ASSERT_TRUE(output(a->write(whole.block)));
  ASSERT_TRUE(output(c->write(whole.block)));
  for (std::uint64_t k = 0; k < 4; ++k) {
    HeldBlock part(k * 1000, 1000, kRate, 20.0, 10.0);
    ASSERT_TRUE(output(b->write(part.block)));
  }
  ASSERT_EQ(ra.read(), 4000u);
  ASSERT_EQ(rb.read(), 4000u);
  ASSERT_EQ(rc.read(), 4000u);
  std::size_t differ = 0;
  for (std::size_t r = 0; r < 4000; ++r) {
    ASSERT_EQ(ra.value(r, 0), rb.value(r, 0)) << r;
    ASSERT_EQ(ra.value(r, 1), rb.value(r, 1)) << r;
    differ += ra.value(r, 0) != rc.value(r, 0);
  }
  EXPECT_GT(differ, 3990u);
}

// Each row carries the index of the output sample it belongs to; a short buffer takes the
// oldest rows first and the rest stay for the next call.
TEST(SimSensor, RowsAreTaggedWithTheirOutputSampleIndex) {
  auto d = sim({{"noise_nm_rms", 0.1}});
  HeldBlock a(500, 300, kRate, 1.0, 1.0), b(800, 200, kRate, 2.0, 2.0);
  ASSERT_TRUE(output(d->write(a.block)));
  ASSERT_TRUE(output(d->write(b.block)));
  test::InputReader in(*d, 350);
  ASSERT_EQ(in.read(), 350u);
  for (std::size_t r = 0; r < 350; ++r)
    ASSERT_EQ(in.sample(r), 500 + r);
  ASSERT_EQ(in.read(), 150u);
  for (std::size_t r = 0; r < 150; ++r)
    ASSERT_EQ(in.sample(r), 850 + r);
  EXPECT_EQ(in.read(), 0u);
  EXPECT_EQ(d->inputs_dropped(), 0u);
}

TEST(SimSensor, BadOptionsNameTheField) {
  const auto error = [](const json& o) {
    SimDriver d;
    const auto r = d.configure(o, kRate);
    return r.ok() ? std::string("accepted") : r.error().field;
  };
  EXPECT_EQ(error({{"sensor", {{"noise_nm_rms", -1}}}}), "driver.options.sensor.noise_nm_rms");
  EXPECT_EQ(error({{"sensor", {{"bandwidth_hz", 0}}}}), "driver.options.sensor.bandwidth_hz");
  EXPECT_EQ(error({{"sensor", {{"offset_nm", 1e7}}}}), "driver.options.sensor.offset_nm");
  EXPECT_EQ(error({{"sensor", {{"seed", -2}}}}), "driver.options.sensor.seed");
  EXPECT_EQ(error({{"sensor", {{"noise", 1}}}}), "driver.options.sensor.noise");
  EXPECT_EQ(error({{"inject", {{"fault_kind", "flood"}}}}), "driver.options.inject.fault_kind");
  EXPECT_EQ(error({{"inject", {{"fault_kind", "none"}}}}), "driver.options.inject.fault_kind");
  EXPECT_EQ(error({{"inject", {{"unreachable", {"x", "w"}}}}}),
            "driver.options.inject.unreachable[1]");
  EXPECT_EQ(error({{"inject", {{"unreachable", {"y", "y"}}}}}),
            "driver.options.inject.unreachable[1]");
  EXPECT_EQ(error({{"inject", {{"fault_at_write", 0}}}}), "driver.options.inject.fault_at_write");
}

}  // namespace
}  // namespace spmscan
