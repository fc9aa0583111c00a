// record.cpp: the little-endian binary encoding and the CSV line of a Record.
#include "drivers/record.hpp"

#include <bit>
#include <charconv>
#include <cstring>

namespace spmscan::record_format {
namespace {

// Byte-wise little-endian stores and loads: the format is fixed whatever the host's order.
template <class U>
void put(std::byte* p, U v) {
  for (std::size_t i = 0; i < sizeof(U); ++i)
    p[i] = static_cast<std::byte>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xFFu);
}
template <class U>
U get(const std::byte* p) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < sizeof(U); ++i)
    v |= std::to_integer<std::uint64_t>(p[i]) << (8 * i);
  return static_cast<U>(v);
}
void put_f64(std::byte* p, double v) {
  put(p, std::bit_cast<std::uint64_t>(v));
}
double get_f64(const std::byte* p) {
  return std::bit_cast<double>(get<std::uint64_t>(p));
}

// Appends text of v at p (within end); returns the new end.
template <class V>
char* text(char* p, char* end, V v) {
  return std::to_chars(p, end, v).ptr;
}

}  // namespace

void encode_header(const Header& h, std::span<std::byte, kHeaderBytes> out) {
  std::memset(out.data(), 0, out.size());
  std::memcpy(out.data(), kMagic.data(), kMagic.size());
  put(out.data() + 8, kVersion);
  put(out.data() + 12, static_cast<std::uint32_t>(kRecordBytes));
  put_f64(out.data() + 16, h.sample_rate_hz);
  put(out.data() + 24, h.flags);
}

bool decode_header(std::span<const std::byte, kHeaderBytes> in, Header* h) {
  if (std::memcmp(in.data(), kMagic.data(), kMagic.size()) != 0) return false;
  if (get<std::uint32_t>(in.data() + 8) != kVersion) return false;
  if (get<std::uint32_t>(in.data() + 12) != kRecordBytes) return false;
  h->sample_rate_hz = get_f64(in.data() + 16);
  h->flags = get<std::uint32_t>(in.data() + 24);
  return true;
}

void encode(const Record& r, std::span<std::byte, kRecordBytes> out) {
  std::byte* p = out.data();
  put(p, r.sample);
  const double f[] = {r.x_V, r.y_V, r.z_V, r.target_x_nm, r.target_y_nm, r.true_x_nm, r.true_y_nm};
  for (std::size_t i = 0; i < 7; ++i)
    put_f64(p + 8 + 8 * i, f[i]);
  put(p + 64, r.line);
  put(p + 68, r.pixel);
  put(p + 72, r.flags);
  put(p + 74, r.enable);
  std::memset(p + 75, 0, kRecordBytes - 75);
}

Record decode(std::span<const std::byte, kRecordBytes> in) {
  const std::byte* p = in.data();
  Record r;
  r.sample = get<std::uint64_t>(p);
  double* f[] = {&r.x_V,         &r.y_V,       &r.z_V,      &r.target_x_nm,
                 &r.target_y_nm, &r.true_x_nm, &r.true_y_nm};
  for (std::size_t i = 0; i < 7; ++i)
    *f[i] = get_f64(p + 8 + 8 * i);
  r.line = get<std::uint32_t>(p + 64);
  r.pixel = get<std::uint32_t>(p + 68);
  r.flags = get<std::uint16_t>(p + 72);
  r.enable = get<std::uint8_t>(p + 74);
  return r;
}

std::size_t format_csv(const Record& r, std::span<char, kCsvLineMax> out) {
  // Worst case: 20 + 5·24 (shortest doubles) + 3 + 10 + 10 + 5 digits and 10 separators < 256.
  char* const begin = out.data();
  char* const end = begin + out.size();
  char* p = text(begin, end, r.sample);
  for (const double v : {r.x_V, r.y_V, r.z_V}) {
    *p++ = ',';
    p = text(p, end, v);
  }
  *p++ = ',';
  p = text(p, end, static_cast<unsigned>(r.enable));
  for (const double v : {r.target_x_nm, r.target_y_nm}) {
    *p++ = ',';
    p = text(p, end, v);
  }
  for (const unsigned v : {r.line, r.pixel, static_cast<unsigned>(r.flags)}) {
    *p++ = ',';
    p = text(p, end, v);
  }
  *p++ = '\n';
  return static_cast<std::size_t>(p - begin);
}

}  // namespace spmscan::record_format
