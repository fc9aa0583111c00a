// test_dac_frame.cpp: the serial-DAC frame encoder against the hand-written data-sheet
// fixtures (tests/drivers/fixtures), and every frame option error naming its field.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "drivers/dac_frame.hpp"
#include "drivers/dac_frame_options.hpp"
#include "fixtures/dac_fixture.hpp"

namespace spmscan {
namespace {

using nlohmann::json;

// The shared options of a driver whose channel limits are the fixture's spans.
driver_options::OutputOptions shared_for(const json& dac) {
  driver_options::OutputOptions o;
  const char* names[kChannels] = {"x", "y", "z"};
  for (int c = 0; c < kChannels; ++c) {
    if (dac.contains("span_V") && dac["span_V"].contains(names[c]) &&
        dac["span_V"][names[c]].size() == 2 &&
        dac["span_V"][names[c]][0] < dac["span_V"][names[c]][1]) {
      o.channels[c].min_V = dac["span_V"][names[c]][0].get<double>();
      o.channels[c].max_V = dac["span_V"][names[c]][1].get<double>();
    } else {
      o.channels[c].min_V = -10;
      o.channels[c].max_V = 10;
    }
    o.channels[c].park_V = o.channels[c].min_V;
  }
  return o;
}

Result<FrameConfig> parse(const json& dac, bool ldac_wired = true) {
  FrameConfig f;
  if (auto e = read_dac_frame({{"dac", dac}}, shared_for(dac), ldac_wired, &f)) return *e;
  return f;
}

TEST(DacFrame, EveryFixtureIsEncodedBitForBit) {
  for (const std::string& name : test::dac_fixture_names()) {
    SCOPED_TRACE(name);
    const test::DacFixture fx = test::read_dac_fixture(name);
    const auto f = parse(fx.config, fx.ldac);
    ASSERT_TRUE(f.ok()) << f.error().message();
    SampleFrame out;
    encode_sample(f.value(), fx.volts, &out);
    ASSERT_EQ(out.count, static_cast<int>(fx.words.size()));
    EXPECT_EQ(out.ldac, fx.ldac);
    for (int w = 0; w < out.count; ++w) {
      EXPECT_EQ(out.bits, static_cast<int>(fx.words[w].size())) << "word " << w;
      EXPECT_EQ(out.words[w], test::bits_value(fx.words[w]))
          << "word " << w << ": expected " << fx.words[w];
    }
  }
}

TEST(DacFrame, Ad5791WordsGoToOneChipPerAxisTheOthersToOne) {
  SampleFrame out;
  encode_sample(parse(test::read_dac_fixture("ad5791_write_dac.txt").config).value(),
                {0.0, 0.0, 0.0}, &out);
  EXPECT_EQ(out.chip[0], 0);
  EXPECT_EQ(out.chip[1], 1);
  EXPECT_EQ(out.chip[2], 2);
  encode_sample(parse(test::read_dac_fixture("ad5686_software_update.txt").config).value(),
                {0.0, 0.0, 0.0}, &out);
  for (int w = 0; w < out.count; ++w)
    EXPECT_EQ(out.chip[w], 0);
}

TEST(DacFrame, VoltsToCodeMapsTheSpanOntoTheCodesAndClamps) {
  EXPECT_EQ(volts_to_code(-10.0, -10.0, 10.0, 16), 0u);
  EXPECT_EQ(volts_to_code(10.0, -10.0, 10.0, 16), 65535u);
  EXPECT_EQ(volts_to_code(0.0, -10.0, 10.0, 16), 32768u);  // 32767.5 rounds up
  EXPECT_EQ(volts_to_code(-11.0, -10.0, 10.0, 16), 0u);
  EXPECT_EQ(volts_to_code(11.0, -10.0, 10.0, 20), 1048575u);
  EXPECT_EQ(volts_to_code(std::nan(""), -10.0, 10.0, 20), 0u);  // never undefined
}

TEST(DacFrame, Ad5791ControlWordIsOffsetBinaryWithTheOutputOn) {
  // Control register (address 010): BIN/2sC DB4 = 1, RBUF DB1 = 1, OPGND DB2 = DACTRI DB3 = 0.
  EXPECT_EQ(kAd5791ControlWord, 0b0'010'0000'0000'0000'0001'0010u);
}

// Each bad option is refused with its field and the allowed values.
void expect_error(const json& dac, const std::string& field, const std::string& allowed_part,
                  bool ldac_wired = true) {
  const auto f = parse(dac, ldac_wired);
  ASSERT_FALSE(f.ok()) << dac.dump();
  EXPECT_EQ(f.error().field, field) << f.error().message();
  EXPECT_NE(f.error().message().find(allowed_part), std::string::npos) << f.error().message();
}

TEST(DacFrameOptions, EachBadFieldIsNamed) {
  expect_error({{"type", "ad9999"}}, "driver.options.dac.type", "ad5791, ad5686, dac8568");
  expect_error({{"type", "ad5686"}, {"bits", 24}}, "driver.options.dac.bits", "12, 14, 16");
  expect_error({{"type", "ad5791"}, {"bits", 16}, {"prefix", 1}}, "driver.options.dac.prefix",
               "no prefix");
  expect_error({{"type", "dac8568"}, {"prefix", 16}}, "driver.options.dac.prefix", "[0, 15]");
  expect_error({{"type", "ad5686"}, {"feature", 1}}, "driver.options.dac.feature", "no feature");
  expect_error({{"type", "ad5686"}, {"address", {{"x", 0}, {"y", 1}, {"z", 4}}}},
               "driver.options.dac.address.z", "[0, 3]");
  expect_error({{"type", "dac8568"}, {"address", {{"x", 0}, {"y", 8}, {"z", 2}}}},
               "driver.options.dac.address.y", "[0, 7]");
  expect_error({{"type", "ad5686"}, {"address", {{"x", 1}, {"y", 1}, {"z", 2}}}},
               "driver.options.dac.address.y", "distinct");
  expect_error({{"type", "ad5791"}, {"address", {{"x", 0}, {"y", 1}, {"z", 2}}}},
               "driver.options.dac.address", "one chip per axis");
  expect_error({{"type", "ad5686"}, {"cpol", 0}, {"cpha", 0}}, "driver.options.dac.cpha",
               "falling");
  expect_error({{"type", "ad5686"}, {"command", "write_dac"}}, "driver.options.dac.command",
               "write_input, write_update");
  expect_error({{"type", "ad5791"}, {"command", "write_input"}}, "driver.options.dac.command",
               "write_dac");
  expect_error({{"type", "ad5686"}, {"update", "ldac"}}, "driver.options.dac.update",
               "an LDAC line", false);
  expect_error({{"type", "ad5791"}, {"update", "software"}}, "driver.options.dac.update",
               "ldac, each");
  expect_error({{"type", "ad5686"}, {"command", "write_update"}, {"update", "ldac"}},
               "driver.options.dac.command", "write_input");
  expect_error({{"type", "ad5686"}, {"colour", 1}}, "driver.options.dac.colour", "unknown");
  expect_error({{"type", "ad5686"}, {"span_V", {{"x", {1, 1}}}}}, "driver.options.dac.span_V.x",
               "[lo, hi]");
}

TEST(DacFrameOptions, ASpanThatDoesNotCoverTheChannelLimitsIsRefused) {
  // The channel may output −10 … 10 V, but code 0 … 65535 only reaches −5 … 5 V.
  FrameConfig f;
  driver_options::OutputOptions shared;
  for (auto& c : shared.channels) {
    c.min_V = -10;
    c.max_V = 10;
  }
  const json options = {{"dac", {{"type", "ad5686"}, {"span_V", {{"x", {-5, 5}}}}}}};
  const auto e = read_dac_frame(options, shared, true, &f);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->field, "driver.options.dac.span_V.x");
  EXPECT_NE(e->message().find("-10"), std::string::npos) << e->message();
  EXPECT_NE(e->message().find("65535"), std::string::npos) << e->message();
}

TEST(DacFrameOptions, ARejectedConfigChangesNothing) {
  FrameConfig f;
  f.bits = 12;
  driver_options::OutputOptions shared;
  EXPECT_TRUE(read_dac_frame({{"dac", {{"type", "ad5686"}, {"bits", 13}}}}, shared, true, &f));
  EXPECT_EQ(f.bits, 12);
  EXPECT_TRUE(read_dac_frame(json::object(), shared, true, &f));  // "dac" is required
}

}  // namespace
}  // namespace spmscan
