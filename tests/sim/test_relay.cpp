// test_relay.cpp: the relay bank — switching at the thresholds, holding between, resets.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "sim/piezo.hpp"
#include "sim/relay_bank.hpp"

namespace spmscan {
namespace {

constexpr double kVsat = 300.0;

// A non-ideal relay, an ideal one at 0 V and a narrow one near the top.
const RelayConfig kRelays{{100.0, 0.0, 250.0}, {-50.0, 0.0, 200.0}, {3.0, 1.0, 7.0}};

TEST(RelayBank, SwitchesExactlyAtItsThresholds) {
  RelayBank b = RelayBank::make(kRelays, kVsat).value();
  EXPECT_EQ(b.output(), -11.0);  // reset(−1): all down
  std::vector<double> up_at(b.size(), NAN), down_at(b.size(), NAN);
  // Up and down in 1 V steps, which land on every threshold.
  for (int dir : {1, -1}) {
    for (int k = 0; k <= 600; ++k) {
      const double v = dir * (-kVsat + k);
      std::vector<int> before(b.size());
      for (std::size_t i = 0; i < b.size(); ++i)
        before[i] = b.state(i);
      const double y0 = b.output(), y = b.step(v);
      double jump = 0.0;
      for (std::size_t i = 0; i < b.size(); ++i) {
        if (b.state(i) == before[i]) continue;
        (dir > 0 ? up_at : down_at)[i] = v;
        jump += 2.0 * kRelays.weights_nm[i] * b.state(i);
      }
      EXPECT_EQ(y - y0, jump) << v;
    }
  }
  for (std::size_t i = 0; i < b.size(); ++i) {
    EXPECT_EQ(up_at[i], kRelays.up_V[i]) << i;
    // An ideal relay sits up at v = α = β: it goes down on the first sample below.
    const bool ideal = kRelays.up_V[i] == kRelays.down_V[i];
    EXPECT_EQ(down_at[i], kRelays.down_V[i] - (ideal ? 1.0 : 0.0)) << i;
  }
}

TEST(RelayBank, HoldsBetweenItsThresholdsAndHasNoRateOrMinorLoopMemory) {
  RelayBank b = RelayBank::make(kRelays, kVsat).value();
  b.step(120.0);  // the first relay up
  EXPECT_EQ(b.state(0), 1);
  for (double v : {-40.0, 90.0, -49.9, 99.9})  // reversals inside (β, α) hold it
    b.step(v);
  EXPECT_EQ(b.state(0), 1);
  b.step(-50.0);
  EXPECT_EQ(b.state(0), -1);
  // A non-finite drive holds the input and the states.
  const double y = b.output();
  EXPECT_EQ(b.step(INFINITY), y);
  EXPECT_EQ(b.input(), -50.0);
}

TEST(RelayBank, DemagnetizedResetIsTheLimitOfADecayingAlternation) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-kVsat, kVsat);
  RelayConfig c;
  for (int i = 0; i < 300; ++i) {
    const double a = u(rng), b = u(rng);
    c.up_V.push_back(std::max(a, b));
    c.down_V.push_back(std::min(a, b));
    c.weights_nm.push_back(1.0);
  }
  c.up_V.push_back(0.0);  // the ideal relay at 0 V sits up at 0 V
  c.down_V.push_back(0.0);
  c.weights_nm.push_back(1.0);
  RelayBank driven = RelayBank::make(c, kVsat).value(), reset = driven;
  const int pairs = 20000;
  for (int k = 0; k < pairs; ++k) {
    const double amp = kVsat * (1.0 - static_cast<double>(k) / pairs);
    driven.step(amp);
    driven.step(-amp);
  }
  driven.step(0.0);
  reset.reset(0);
  int ups = 0;
  for (std::size_t i = 0; i < c.up_V.size(); ++i) {
    EXPECT_EQ(reset.state(i), driven.state(i)) << c.up_V[i] << " " << c.down_V[i];
    ups += reset.state(i) > 0;
  }
  EXPECT_GT(ups, 50);
  EXPECT_LT(ups, 250);
  EXPECT_EQ(reset.output(), driven.output());
  reset.reset(1);
  EXPECT_EQ(reset.output(), static_cast<double>(c.up_V.size()));
}

TEST(RelayBank, ConfigErrorsNameThePath) {
  auto err = [](auto edit) {
    PiezoConfig c;
    c.relays = kRelays;
    edit(c);
    auto r = SimPiezo::make(c);
    EXPECT_FALSE(r.ok());
    return r.ok() ? ParamError{} : r.error();
  };
  const ParamError d = err([](PiezoConfig& c) { c.relays.down_V[0] = 110.0; });
  EXPECT_EQ(d.field, "relays.down_V[0]");
  EXPECT_EQ(d.value, "110");
  EXPECT_EQ(d.allowed, "-300 … relays.up_V[0] = 100 V");
  EXPECT_EQ(err([](PiezoConfig& c) { c.relays.up_V[2] = 301.0; }).field, "relays.up_V[2]");
  EXPECT_EQ(err([](PiezoConfig& c) { c.relays.down_V[1] = -300.5; }).field, "relays.down_V[1]");
  EXPECT_EQ(err([](PiezoConfig& c) { c.relays.weights_nm[1] = -1.0; }).field,
            "relays.weights_nm[1]");
  EXPECT_EQ(err([](PiezoConfig& c) { c.relays.weights_nm.push_back(1.0); }).field,
            "relays.weights_nm");
  EXPECT_EQ(err([](PiezoConfig& c) { c.relays.down_V.pop_back(); }).field, "relays.down_V");
  // The banks are checked against the drive range of the Preisach part.
  EXPECT_EQ(err([](PiezoConfig& c) { c.hysteresis.v_sat_V = 200.0; }).field, "relays.up_V[2]");
}

}  // namespace
}  // namespace spmscan
