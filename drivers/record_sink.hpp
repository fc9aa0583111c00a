// record_sink.hpp: the blocking end of an I/O queue — where records go (a CSV or binary file).
#pragma once

#include <memory>
#include <span>
#include <string>

#include "drivers/record.hpp"

namespace spmscan {

/// A blocking consumer of records, called only from an I/O queue's thread (never RT).
class RecordSink {
 public:
  virtual ~RecordSink() = default;
  /// Writes records (may block); false on failure, with the reason in error().
  virtual bool write(std::span<const Record> records) = 0;
  /// Flushes and closes; false on failure, with the reason in error().
  virtual bool close() = 0;
  /// Why the last write() or close() failed.
  virtual std::string error() const = 0;
};

/// The on-disk encodings of a record file.
enum class RecordFormat { kCsv, kBinary };

/// Creates (truncating) the file at path and writes its header: the CSV header line, or the
/// binary header carrying h. nullptr on failure, with the path and errno text in *error.
std::unique_ptr<RecordSink> open_record_file(const std::string& path, RecordFormat format,
                                             const record_format::Header& h, std::string* error);

}  // namespace spmscan
