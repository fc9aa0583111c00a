// record.hpp: one output sample as the file and sim drivers record it, and its on-disk encodings.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace spmscan {

/// One output sample with its metadata; for the sim driver also the simulated true
/// displacement (NaN in records of drivers without one). Trivially copyable: it travels through
/// the I/O queue's ring by value.
struct Record {
  std::uint64_t sample = 0;  ///< engine sample index
  double x_V = 0.0;          ///< X drive
  double y_V = 0.0;          ///< Y drive
  double z_V = 0.0;          ///< Z drive (plane/tilt term)
  double target_x_nm = 0.0;  ///< intended X target
  double target_y_nm = 0.0;  ///< intended Y target
  double true_x_nm = 0.0;    ///< simulated true X displacement (NaN without one)
  double true_y_nm = 0.0;    ///< simulated true Y displacement (NaN without one)
  std::uint32_t line = 0;    ///< RasterTag::line
  std::uint32_t pixel = 0;   ///< RasterTag::pixel (kNoPixel outside the image)
  std::uint16_t flags = 0;   ///< RasterTag::flags (RasterFlag bits)
  std::uint8_t enable = 0;   ///< amplifier enable, 0 or 1

  friend bool operator==(const Record&, const Record&) = default;
};

/// The binary record file: a 32-byte header, then 80-byte records, all little-endian.
namespace record_format {

/// Header bytes 0–7.
inline constexpr std::array<char, 8> kMagic = {'S', 'P', 'M', 'S', 'R', 'E', 'C', '\0'};
inline constexpr std::uint32_t kVersion = 1;     ///< header bytes 8–11
inline constexpr std::size_t kHeaderBytes = 32;  ///< size of the header
inline constexpr std::size_t kRecordBytes = 80;  ///< size of one record (header bytes 12–15)
inline constexpr std::uint32_t kHasTruePosition = 1u;  ///< header flags bit: true_* are valid

/// What the header says besides the magic, version and record size.
struct Header {
  double sample_rate_hz = 0.0;  ///< bytes 16–23 (f64)
  std::uint32_t flags = 0;      ///< bytes 24–27 (kHasTruePosition); bytes 28–31 are zero
};

/// Writes the 32 header bytes.
void encode_header(const Header& h, std::span<std::byte, kHeaderBytes> out);
/// Reads a header; false when the magic, version or record size do not match.
bool decode_header(std::span<const std::byte, kHeaderBytes> in, Header* h);

/// Writes one record's 80 bytes: sample u64 at 0; x_V, y_V, z_V, target_x_nm, target_y_nm,
/// true_x_nm, true_y_nm f64 at 8 … 56; line u32 at 64; pixel u32 at 68; flags u16 at 72;
/// enable u8 at 74; bytes 75–79 zero.
void encode(const Record& r, std::span<std::byte, kRecordBytes> out);
/// Reads one record's 80 bytes.
Record decode(std::span<const std::byte, kRecordBytes> in);

/// The CSV header line of the file driver (no newline).
inline constexpr std::string_view kCsvHeader =
    "sample,x_V,y_V,z_V,enable,target_x_nm,target_y_nm,line,pixel,flags";
/// Longest CSV line format_csv writes, newline included.
inline constexpr std::size_t kCsvLineMax = 256;
/// Writes r as one CSV line with a trailing newline (doubles in their shortest round-trip
/// form); returns the characters written.
std::size_t format_csv(const Record& r, std::span<char, kCsvLineMax> out);

}  // namespace record_format

}  // namespace spmscan
