// test_gpio_spi.cpp: the SPI bit-banger on the recording GPIO back end — its transitions
// decoded back into bits per CPOL/CPHA match the hand-written data-sheet fixtures, LDAC comes
// after the sample's last word, and the sync outputs rise at line and frame starts.
#include <gtest/gtest.h>

#include "drivers/dac_frame_options.hpp"
#include "drivers/gpio_spi.hpp"
#include "fixtures/dac_fixture.hpp"
#include "fixtures/spi_decode.hpp"
#include "scan/raster.hpp"

namespace spmscan {
namespace {

// Outputs: 0 SCLK, 1 SDI, 2 … 4 CS of chips 0 … 2, 5 LDAC, 6 line sync, 7 frame sync, 8 pixel.
constexpr int kLines = 9;

struct Bench {
  SpiWiring w;
  FrameConfig f;
  std::unique_ptr<RecordingLines> lines;
  std::unique_ptr<GpioSpi> spi;

  explicit Bench(const nlohmann::json& dac, bool ldac = true) {
    w.sclk = 0;
    w.sdi = 1;
    w.cs = {2, 3, 4};
    w.ldac = ldac ? 5 : -1;
    w.line_sync = 6;
    w.frame_sync = 7;
    w.pixel_clock = 8;
    driver_options::OutputOptions shared;
    for (int c = 0; c < kChannels; ++c) {
      shared.channels[c].min_V = dac["span_V"][c == 0 ? "x" : c == 1 ? "y" : "z"][0];
      shared.channels[c].max_V = dac["span_V"][c == 0 ? "x" : c == 1 ? "y" : "z"][1];
    }
    auto e = read_dac_frame({{"dac", dac}}, shared, ldac, &f);
    EXPECT_FALSE(e.has_value()) << e->message();
    GpioLineConfig lc;
    for (int i = 0; i < kLines; ++i) {
      lc.offsets.push_back(static_cast<unsigned>(i));
      lc.initial.push_back(spi_idle_level(w, f.mode, i));
    }
    lines = std::make_unique<RecordingLines>(lc);
    std::string error;
    EXPECT_TRUE(lines->open(&error));
    spi = std::make_unique<GpioSpi>(lines.get(), w, f.mode);
  }
  test::DecodeLines decode() const {
    return {w.sclk, w.sdi, w.ldac, {2, 3, 4}, f.mode.cpol, f.mode.cpha};
  }
  std::vector<bool> initial() const {
    std::vector<bool> v;
    for (int i = 0; i < kLines; ++i)
      v.push_back(lines->initial(i));
    return v;
  }
};

TEST(GpioSpi, RecordedTransitionsDecodeToTheFixtureBits) {
  for (const std::string& name : test::dac_fixture_names()) {
    SCOPED_TRACE(name);
    const test::DacFixture fx = test::read_dac_fixture(name);
    Bench b(fx.config, fx.ldac);
    SampleFrame frame;
    encode_sample(b.f, fx.volts, &frame);
    b.spi->sample(frame, 0, false);
    const auto events = test::decode_spi(b.lines->transitions(), b.decode(), b.initial());
    std::vector<std::string> expected;
    const bool one_chip_per_axis = b.f.type == DacType::kAd5791;
    for (std::size_t k = 0; k < fx.words.size(); ++k)
      expected.push_back("w" + std::to_string(one_chip_per_axis ? k : 0) + ":" + fx.words[k]);
    if (fx.ldac) expected.push_back("ldac");
    std::vector<std::string> got;
    for (const auto& e : events)
      got.push_back(e.text);
    EXPECT_EQ(got, expected);
    // Every line back at rest: CS and LDAC high, SCLK at CPOL (the data line may rest anywhere).
    for (int i : {0, 2, 3, 4, 5})
      EXPECT_EQ(b.lines->level(i), b.lines->initial(i)) << "line " << i;
  }
}

TEST(GpioSpi, LdacPulsesOnceAfterTheLastWordOfEachSample) {
  const test::DacFixture fx = test::read_dac_fixture("ad5686_write_input.txt");
  Bench b(fx.config);
  SampleFrame frame;
  for (int s = 0; s < 3; ++s) {
    encode_sample(b.f, {0.1 * s, 0.2, 0.3}, &frame);
    b.spi->sample(frame, 0, false);
  }
  const auto events = test::decode_spi(b.lines->transitions(), b.decode(), b.initial());
  ASSERT_EQ(events.size(), 12u);
  for (int s = 0; s < 3; ++s) {
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(events[4 * s + k].text.substr(0, 3), "w0:");
    EXPECT_EQ(events[4 * s + 3].text, "ldac");
  }
  // The LDAC pulse rises again before the next sample's first select.
  const auto& tr = b.lines->transitions();
  const std::size_t ldac_low = events[3].at;
  ASSERT_LT(ldac_low + 1, tr.size());
  EXPECT_EQ(tr[ldac_low + 1].line, 5);
  EXPECT_TRUE(tr[ldac_low + 1].level);
}

TEST(GpioSpi, SyncOutputsRiseAtLineAndFrameStartsAndThePixelClockAtImageSamples) {
  const test::DacFixture fx = test::read_dac_fixture("dac8568_write_input.txt");
  Bench b(fx.config);
  SampleFrame frame;
  encode_sample(b.f, fx.volts, &frame);
  const std::uint16_t first = RasterFlag::kFrameStart | RasterFlag::kLineStart;
  struct S {
    std::uint16_t flags;
    bool pixel;
  };
  const S samples[] = {{first, false}, {0, true}, {0, true}, {RasterFlag::kLineStart, false}};
  // For each sample: the levels of line sync, frame sync, pixel clock after it.
  const bool after[4][3] = {
      {true, true, false}, {false, false, true}, {false, false, true}, {true, false, false}};
  std::size_t rises = 0;
  for (int s = 0; s < 4; ++s) {
    b.spi->sample(frame, samples[s].flags, samples[s].pixel);
    EXPECT_EQ(b.lines->level(6), after[s][0]) << s;
    EXPECT_EQ(b.lines->level(7), after[s][1]) << s;
    EXPECT_EQ(b.lines->level(8), after[s][2]) << s;
    // A rising sync edge comes after this sample's LDAC: the outputs already changed.
    const auto& tr = b.lines->transitions();
    std::size_t last_ldac = 0;
    for (std::size_t i = 0; i < tr.size(); ++i) {
      if (tr[i].line == 5 && !tr[i].level) last_ldac = i;
      if (tr[i].line >= 6 && tr[i].level && i > rises) {
        EXPECT_GT(i, last_ldac) << "sample " << s;
        rises = i;
      }
    }
  }
  // The pixel clock makes one rising edge per image sample: two.
  int pixel_rises = 0;
  for (const auto& t : b.lines->transitions())
    pixel_rises += t.line == 8 && t.level;
  EXPECT_EQ(pixel_rises, 2);
}

TEST(GpioSpi, TheRecordingTimesEveryTransitionInOrder) {
  const test::DacFixture fx = test::read_dac_fixture("ad5791_write_dac.txt");
  Bench b(fx.config);
  SampleFrame frame;
  encode_sample(b.f, fx.volts, &frame);
  b.spi->sample(frame, 0, false);
  const auto& tr = b.lines->transitions();
  ASSERT_GT(tr.size(), 3u * 24u);
  for (std::size_t i = 1; i < tr.size(); ++i)
    EXPECT_LE(tr[i - 1].t_ns, tr[i].t_ns);
}

}  // namespace
}  // namespace spmscan
