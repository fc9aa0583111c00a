// bench_gpio.cpp: the bit-banged serial-DAC frame rate on the recording GPIO back end (the
// gpio_dac driver's I/O-thread sink, unpaced) beside the same run's encoder alone; the figure
// kGpioDacDefaultRateHz declares. A real libgpiod line could not be measured here (no chip).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <vector>

#include "bench_figure.hpp"
#include "drivers/dac_frame.hpp"
#include "drivers/gpio_dac_driver.hpp"
#include "drivers/gpio_dac_sink.hpp"
#include "drivers/gpio_lines.hpp"
#include "drivers/spidev_transfer.hpp"
#include "scan/raster.hpp"

namespace {

using namespace spmscan;
using clock_type = std::chrono::steady_clock;

constexpr int kSamples = 20000;  // per repeat
constexpr int kRepeats = 7;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// An AD5686 on SCLK, SDI, CS, LDAC, line sync, frame sync, pixel clock (outputs 0 … 6) and an
// interlock input: what config/gpio-dac.json wires.
struct Rig {
  SpiWiring w{0, 1, {2, -1, -1}, 3, 4, 5, 6};
  FrameConfig f;
  GpioLineConfig lc;
  Rig() {
    f.type = DacType::kAd5686;
    f.address = {0, 1, 3};
    f.span_V = {{{-300, 300}, {-300, 300}, {-10, 10}}};
    for (int i = 0; i < 7; ++i) {
      lc.offsets.push_back(static_cast<unsigned>(i));
      lc.initial.push_back(spi_idle_level(w, f.mode, i));
    }
    lc.interlock = 26;
  }
};

std::vector<Record> scan_records() {
  std::vector<Record> r(kSamples);
  for (int i = 0; i < kSamples; ++i) {
    r[i].sample = static_cast<std::uint64_t>(i);
    r[i].x_V = 250.0 * std::sin(i * 1e-3);
    r[i].y_V = -100.0 + 0.01 * i;
    r[i].z_V = 0.5;
    r[i].flags = i % 200 == 0 ? RasterFlag::kLineStart : 0;
    r[i].pixel = i % 200 < 180 ? static_cast<std::uint32_t>(i % 200) : kNoPixel;
  }
  return r;
}

}  // namespace

int main() {
  const Rig rig;
  const std::vector<Record> records = scan_records();
  RecordingLines lines(rig.lc, static_cast<std::size_t>(kSamples) * 200);
  std::string error;
  lines.open(&error);
  std::vector<double> sink_rate, encode_rate;
  double transitions = 0;
  std::uint64_t checksum = 0;
  for (int k = 0; k < kRepeats; ++k) {
    std::atomic<std::uint64_t> fault{0};
    GpioDacSink sink(&lines, rig.w, rig.f, 1e6, false, &fault);
    lines.clear();
    auto t0 = clock_type::now();
    sink.write(records);
    auto t1 = clock_type::now();
    sink_rate.push_back(kSamples / std::chrono::duration<double>(t1 - t0).count());
    transitions = static_cast<double>(lines.transitions().size()) / kSamples;
    SampleFrame frame;
    t0 = clock_type::now();
    for (const Record& r : records) {
      encode_sample(rig.f, {r.x_V, r.y_V, r.z_V}, &frame);
      checksum += frame.words[0] ^ frame.words[2];
    }
    t1 = clock_type::now();
    encode_rate.push_back(kSamples / std::chrono::duration<double>(t1 - t0).count());
  }
  bench::report("gpio_dac_recording_frames_per_s", median(sink_rate), "frames/s",
                median(encode_rate), "dac_frame_encode_alone_frames_per_s",
                {{"dac", "ad5686, 3 words + LDAC + sync outputs + interlock poll"},
                 {"transitions_per_frame", transitions},
                 {"declared_max_update_rate_hz", kGpioDacDefaultRateHz},
                 {"libgpiod", "not measured: this machine has no GPIO chip"},
                 {"checksum", checksum}});
  return 0;
}
