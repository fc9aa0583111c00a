// dac_frame.hpp: serial-DAC frames — volts → code → the SPI words of one sample (AD5791,
// AD5686, DAC8568 families), pure and RT-safe; the frame formats are in docs/drivers.md.
#pragma once

#include <array>
#include <cstdint>

#include "drivers/driver_fault.hpp"

namespace spmscan {

/// The DAC families a serial-DAC driver can frame for.
enum class DacType : std::uint8_t {
  kAd5791,   ///< AD5791/AD5781/AD5760: one channel, 24-bit frame R/W̄ | 3 address | 20 data
  kAd5686,   ///< AD5686R/AD5685R/AD5684R: 4 channels, 24-bit frame 4 command | 4 one-hot | 16
  kDac8568,  ///< DAC8568/DAC8168/DAC7568: 8 channels, 32-bit frame 4 prefix | 4 control | 4 |
             ///< 16 data | 4 feature
};

/// What the per-axis word asks the DAC to do.
enum class DacCommand : std::uint8_t {
  kWriteDac,     ///< AD5791: write the DAC register (output changes at LDAC, or SYNC with LDAC low)
  kWriteInput,   ///< AD5686 0001 / DAC8568 0000: write input register n (output changes at LDAC)
  kWriteUpdate,  ///< AD5686 / DAC8568 0011: write and update DAC channel n (at once, alone)
};

/// How all axes of one sample change together.
enum class DacUpdate : std::uint8_t {
  kLdac,      ///< one LDAC pulse after the last word (a wired LDAC line)
  kSoftware,  ///< AD5686: an extra "update DAC registers" word; DAC8568: the last word updates all
  kEach,      ///< no common update: each axis changes at its own word (LDAC tied low)
};

/// SPI clock polarity (idle level of SCLK) and phase (0: data sampled on the leading edge,
/// 1: on the trailing edge).
struct SpiMode {
  bool cpol = true;
  bool cpha = false;
};

/// The most words one sample takes: one per axis and one software-update word.
inline constexpr int kMaxSampleWords = kChannels + 1;

/// What a DAC family's frame is (the data sheets' input shift register diagrams).
struct DacSpec {
  const char* name;         ///< "ad5791", "ad5686", "dac8568"
  int frame_bits;           ///< bits per SPI word
  int data_lsb;             ///< bit of the data field's LSB at full resolution
  int max_bits;             ///< the data field's width
  std::array<int, 3> bits;  ///< the family's resolutions (ascending)
  int addresses;            ///< channels per chip (1: no address field)
  bool has_prefix;          ///< DAC8568's prefix and feature bits
};

/// The spec of a family (one home for every frame constant).
const DacSpec& dac_spec(DacType type);

/// The AD5791 control register word written at activate: R/W̄ 0, address 010, BIN/2sC = 1
/// (offset binary), OPGND = 0 and DACTRI = 0 (output on), RBUF = 1 (the power-on value).
inline constexpr std::uint32_t kAd5791ControlWord = (0b010u << 20) | (1u << 4) | (1u << 1);

/// A configured frame: the family, resolution, command, update mode, SPI mode and the
/// per-axis address and volts span (volts at code 0 and at the full-scale code).
struct FrameConfig {
  DacType type = DacType::kAd5686;
  int bits = 16;
  DacCommand command = DacCommand::kWriteInput;
  DacUpdate update = DacUpdate::kLdac;
  SpiMode mode{};
  std::uint32_t prefix = 0;                               ///< DAC8568 DB31…DB28
  std::uint32_t feature = 0;                              ///< DAC8568 DB3…DB0
  std::array<std::uint32_t, kChannels> address{0, 1, 2};  ///< channel index on the chip
  std::array<std::array<double, 2>, kChannels> span_V{{{-10, 10}, {-10, 10}, {-10, 10}}};
};

/// The SPI words of one sample, in the order they are clocked out.
struct SampleFrame {
  std::array<std::uint32_t, kMaxSampleWords> words{};
  std::array<std::uint8_t, kMaxSampleWords> chip{};  ///< chip-select index of each word
  int count = 0;                                     ///< words used
  int bits = 0;                                      ///< bits per word
  bool ldac = false;                                 ///< pulse LDAC after the last word
};

/// round((v − lo) / (hi − lo) · (2^bits − 1)), clamped to [0, 2^bits − 1].
std::uint32_t volts_to_code(double v, double lo, double hi, int bits) noexcept;
/// The word that writes code to axis c (its address, the command; DAC8568 prefix, feature).
std::uint32_t encode_word(const FrameConfig& f, int c, DacCommand command,
                          std::uint32_t code) noexcept;
/// The words of one sample (X, Y, Z in that order, then a software update word) and whether
/// an LDAC pulse follows. Chips: AD5791 word c on chip c, the multi-channel families chip 0.
void encode_sample(const FrameConfig& f, const std::array<double, kChannels>& volts,
                   SampleFrame* out) noexcept;

}  // namespace spmscan
