// record_log.hpp: the sim driver's record file read whole, and the complete frames found in it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "drivers/record.hpp"
#include "scan/raster.hpp"

namespace spmscan::e2e {

/// Every sample of one record file, in order.
struct RecordLog {
  record_format::Header header{};  ///< sample rate and flags
  std::vector<Record> records;     ///< one per output sample
};

/// Reads a whole record file; false (with *error) when it is missing, truncated or not one.
inline bool read_record_log(const std::filesystem::path& path, RecordLog* log, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = "cannot open " + path.string();
    return false;
  }
  std::array<std::byte, record_format::kHeaderBytes> head{};
  if (!in.read(reinterpret_cast<char*>(head.data()), head.size()) ||
      !record_format::decode_header(head, &log->header)) {
    *error = path.string() + ": no record-file header";
    return false;
  }
  const auto bytes = std::filesystem::file_size(path) - record_format::kHeaderBytes;
  log->records.clear();
  log->records.reserve(bytes / record_format::kRecordBytes);
  std::array<std::byte, record_format::kRecordBytes> rec{};
  while (in.read(reinterpret_cast<char*>(rec.data()), rec.size()))
    log->records.push_back(record_format::decode(rec));
  return true;
}

/// Records [begin, end) of one frame: from its kFrameStart sample to its kFrameEnd sample, i.e.
/// every image line (the slow-axis return is not included).
struct FrameSpan {
  std::size_t begin = 0;  ///< index of the kFrameStart record
  std::size_t end = 0;    ///< one past the kFrameEnd record
};

/// The frames of a log whose image part is complete, in order. A scan restarted by scan.start
/// begins a new frame with kFrameStart, so a frame cut short (stop, park) has no kFrameEnd and
/// is left out.
inline std::vector<FrameSpan> complete_frames(const std::vector<Record>& r) {
  std::vector<FrameSpan> frames;
  bool open = false;
  FrameSpan f;
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (r[i].flags & RasterFlag::kFrameStart) {
      open = true;
      f.begin = i;
    }
    if (open && (r[i].flags & RasterFlag::kFrameEnd)) {
      f.end = i + 1;
      frames.push_back(f);
      open = false;
    }
  }
  return frames;
}

/// Consecutive records are consecutive engine samples (no gap, no repeat) over [begin, end).
inline bool contiguous(const std::vector<Record>& r, std::size_t begin, std::size_t end) {
  for (std::size_t i = begin + 1; i < end; ++i)
    if (r[i].sample != r[i - 1].sample + 1) return false;
  return true;
}

}  // namespace spmscan::e2e
