// record_file.cpp: parsing binary and CSV record files.
#include "drivers/record_file.hpp"

#include <charconv>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string_view>

namespace spmscan {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

// Parses one CSV field of type V from [p, end) up to the next comma (or the end).
template <class V>
bool field(const char*& p, const char* end, V* out) {
  const auto r = std::from_chars(p, end, *out);
  if (r.ec != std::errc() || (r.ptr != end && *r.ptr != ',')) return false;
  p = r.ptr == end ? end : r.ptr + 1;
  return true;
}

bool parse_csv_line(std::string_view line, Record* r) {
  const char* p = line.data();
  const char* const end = p + line.size();
  unsigned enable = 0, flags = 0;
  const bool ok = field(p, end, &r->sample) && field(p, end, &r->x_V) && field(p, end, &r->y_V) &&
                  field(p, end, &r->z_V) && field(p, end, &enable) &&
                  field(p, end, &r->target_x_nm) && field(p, end, &r->target_y_nm) &&
                  field(p, end, &r->line) && field(p, end, &r->pixel) && field(p, end, &flags);
  if (!ok || p != end || enable > 1 || flags > 0xFFFFu) return false;
  r->enable = static_cast<std::uint8_t>(enable);
  r->flags = static_cast<std::uint16_t>(flags);
  r->true_x_nm = r->true_y_nm = std::numeric_limits<double>::quiet_NaN();
  return true;
}

}  // namespace

RecordFile read_record_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open");
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  RecordFile f;
  namespace rf = record_format;
  if (data.size() >= rf::kMagic.size() &&
      std::memcmp(data.data(), rf::kMagic.data(), rf::kMagic.size()) == 0) {
    const auto* bytes = reinterpret_cast<const std::byte*>(data.data());
    rf::Header h;
    if (data.size() < rf::kHeaderBytes ||
        !rf::decode_header(std::span<const std::byte, rf::kHeaderBytes>(bytes, rf::kHeaderBytes),
                           &h))
      fail(path, "unsupported record header (version or record size)");
    const std::size_t body = data.size() - rf::kHeaderBytes;
    if (body % rf::kRecordBytes != 0)
      fail(path, "truncated record at byte " +
                     std::to_string(rf::kHeaderBytes + body / rf::kRecordBytes * rf::kRecordBytes));
    f.sample_rate_hz = h.sample_rate_hz;
    f.has_true_position = (h.flags & rf::kHasTruePosition) != 0;
    f.records.reserve(body / rf::kRecordBytes);
    for (std::size_t off = rf::kHeaderBytes; off < data.size(); off += rf::kRecordBytes)
      f.records.push_back(
          rf::decode(std::span<const std::byte, rf::kRecordBytes>(bytes + off, rf::kRecordBytes)));
    return f;
  }
  std::string_view rest(data);
  std::size_t line_no = 0;
  while (!rest.empty()) {
    const std::size_t nl = rest.find('\n');
    const std::string_view line = rest.substr(0, nl);
    rest = nl == std::string_view::npos ? std::string_view() : rest.substr(nl + 1);
    ++line_no;
    if (line_no == 1) {
      if (line != rf::kCsvHeader) fail(path, "line 1 is not the record CSV header");
      continue;
    }
    Record r;
    if (!parse_csv_line(line, &r)) fail(path, "line " + std::to_string(line_no) + " is malformed");
    f.records.push_back(r);
  }
  if (line_no == 0) fail(path, "empty file");
  return f;
}

std::vector<Record> read_records(const std::string& path) {
  return read_record_file(path).records;
}

}  // namespace spmscan
