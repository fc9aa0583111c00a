// dac_frame.cpp: the serial-DAC frame encoders (AD5791, AD5686, DAC8568 families).
#include "drivers/dac_frame.hpp"

#include <cmath>

namespace spmscan {
namespace {

// The data sheets' input shift registers (docs/drivers.md, "Frame formats").
constexpr DacSpec kSpecs[] = {
    // AD5791: R/W̄ DB23 | A2…A0 DB22…DB20 | D19…D0 DB19…DB0.
    {"ad5791", 24, 0, 20, {16, 18, 20}, 1, false},
    // AD5686R: C3…C0 DB23…DB20 | A3…A0 (one-hot D C B A) DB19…DB16 | D15…D0.
    {"ad5686", 24, 0, 16, {12, 14, 16}, 4, false},
    // DAC8568: prefix DB31…DB28 | C3…C0 DB27…DB24 | A3…A0 DB23…DB20 | D15…D0 DB19…DB4 |
    // feature DB3…DB0.
    {"dac8568", 32, 4, 16, {12, 14, 16}, 8, true},
};

constexpr std::uint32_t kAd5791DacRegister = 0b001;  // register address of the DAC register
constexpr std::uint32_t kAd5686UpdateDac = 0b0010;   // update DAC register n from input n
constexpr std::uint32_t kDac8568UpdateAll = 0b0010;  // write input n, update all DAC registers

// The 4-bit command of the AD5686 / DAC8568 for a per-axis command.
std::uint32_t command_code(DacType type, DacCommand c) {
  if (c == DacCommand::kWriteUpdate) return 0b0011;     // both families
  return type == DacType::kAd5686 ? 0b0001u : 0b0000u;  // write input register n
}

}  // namespace

const DacSpec& dac_spec(DacType type) {
  return kSpecs[static_cast<int>(type)];
}

std::uint32_t volts_to_code(double v, double lo, double hi, int bits) noexcept {
  const double full = std::exp2(bits) - 1.0;
  const double code = std::round((v - lo) / (hi - lo) * full);
  if (!(code > 0.0)) return 0;  // also NaN
  return code >= full ? static_cast<std::uint32_t>(full) : static_cast<std::uint32_t>(code);
}

std::uint32_t encode_word(const FrameConfig& f, int c, DacCommand command,
                          std::uint32_t code) noexcept {
  const DacSpec& s = dac_spec(f.type);
  const std::uint32_t data = code << (s.data_lsb + s.max_bits - f.bits);  // left-aligned
  switch (f.type) {
    case DacType::kAd5791:
      return (kAd5791DacRegister << 20) | data;  // R/W̄ = 0: write
    case DacType::kAd5686:
      return (command_code(f.type, command) << 20) | ((1u << f.address[c]) << 16) | data;
    case DacType::kDac8568:
      return (f.prefix << 28) | (command_code(f.type, command) << 24) | (f.address[c] << 20) |
             data | f.feature;
  }
  return 0;
}

void encode_sample(const FrameConfig& f, const std::array<double, kChannels>& volts,
                   SampleFrame* out) noexcept {
  out->bits = dac_spec(f.type).frame_bits;
  out->count = 0;
  for (int c = 0; c < kChannels; ++c) {
    const std::uint32_t code = volts_to_code(volts[c], f.span_V[c][0], f.span_V[c][1], f.bits);
    out->words[c] = encode_word(f, c, f.command, code);
    out->chip[c] = static_cast<std::uint8_t>(f.type == DacType::kAd5791 ? c : 0);
    out->count = c + 1;
  }
  out->ldac = f.update == DacUpdate::kLdac;
  if (f.update != DacUpdate::kSoftware) return;
  if (f.type == DacType::kDac8568) {  // the last axis' word updates every DAC register
    out->words[kChannels - 1] =
        (out->words[kChannels - 1] & ~(0xFu << 24)) | (kDac8568UpdateAll << 24);
  } else {  // AD5686: one more word, update DAC registers of every axis' channel
    std::uint32_t mask = 0;
    for (int c = 0; c < kChannels; ++c)
      mask |= 1u << f.address[c];
    out->words[out->count] = (kAd5686UpdateDac << 20) | (mask << 16);
    out->chip[out->count] = 0;
    ++out->count;
  }
}

}  // namespace spmscan
