// record_file.hpp: reading a record file back (binary or CSV) — for tests and offline tools.
#pragma once

#include <string>
#include <vector>

#include "drivers/record.hpp"

namespace spmscan {

/// A record file as read back.
struct RecordFile {
  double sample_rate_hz = 0.0;     ///< from the binary header; 0 for CSV (it has none)
  bool has_true_position = false;  ///< true_x_nm/true_y_nm hold a simulated displacement
  std::vector<Record> records;     ///< every record, in file order
};

/// Reads a file the file or sim driver wrote: binary when it opens with the record magic, else
/// CSV with the file driver's header (true_* are NaN). Throws std::runtime_error naming the
/// path and the offending line or byte offset.
RecordFile read_record_file(const std::string& path);

/// The records of read_record_file(path).
std::vector<Record> read_records(const std::string& path);

}  // namespace spmscan
