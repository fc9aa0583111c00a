// record_sink.cpp: record files written with stdio from the I/O thread.
#include "drivers/record_sink.hpp"

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace spmscan {
namespace {

class FileSink final : public RecordSink {
 public:
  FileSink(std::FILE* f, std::string path, RecordFormat format)
      : f_(f), path_(std::move(path)), format_(format) {}
  ~FileSink() override {
    if (f_ != nullptr) std::fclose(f_);
  }

  bool write(std::span<const Record> records) override {
    if (f_ == nullptr) return fail("write after close", 0);
    bytes_.clear();
    if (format_ == RecordFormat::kBinary) {
      bytes_.resize(records.size() * record_format::kRecordBytes);
      for (std::size_t i = 0; i < records.size(); ++i)
        record_format::encode(records[i], std::span<std::byte, record_format::kRecordBytes>(
                                              bytes_.data() + i * record_format::kRecordBytes,
                                              record_format::kRecordBytes));
    } else {
      bytes_.resize(records.size() * record_format::kCsvLineMax);
      std::size_t n = 0;
      for (const Record& r : records)
        n += record_format::format_csv(
            r, std::span<char, record_format::kCsvLineMax>(
                   reinterpret_cast<char*>(bytes_.data() + n), record_format::kCsvLineMax));
      bytes_.resize(n);
    }
    return put(bytes_.data(), bytes_.size());
  }

  bool close() override {
    if (f_ == nullptr) return error_.empty();
    const bool flushed = std::fflush(f_) == 0;
    const int flush_errno = errno;
    const bool closed = std::fclose(f_) == 0;
    const int close_errno = errno;
    f_ = nullptr;
    if (!flushed) return fail("flush", flush_errno);
    if (!closed) return fail("close", close_errno);
    return true;
  }

  std::string error() const override { return error_; }

  bool put(const void* data, std::size_t n) {
    if (n > 0 && std::fwrite(data, 1, n, f_) != n) return fail("write", errno);
    return true;
  }

 private:
  bool fail(const char* what, int err) {
    error_ =
        path_ + ": " + what + " failed" + (err != 0 ? std::string(": ") + std::strerror(err) : "");
    return false;
  }

  std::FILE* f_;
  std::string path_;
  RecordFormat format_;
  std::vector<std::byte> bytes_;  // one batch, encoded
  std::string error_;
};

}  // namespace

std::unique_ptr<RecordSink> open_record_file(const std::string& path, RecordFormat format,
                                             const record_format::Header& h, std::string* error) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) {
    *error = path + ": cannot create: " + std::strerror(errno);
    return nullptr;
  }
  auto sink = std::make_unique<FileSink>(f, path, format);
  bool ok;
  if (format == RecordFormat::kBinary) {
    std::array<std::byte, record_format::kHeaderBytes> head;
    record_format::encode_header(h, head);
    ok = sink->put(head.data(), head.size());
  } else {
    const std::string line = std::string(record_format::kCsvHeader) + "\n";
    ok = sink->put(line.data(), line.size());
  }
  if (!ok) {
    *error = sink->error();
    return nullptr;
  }
  return sink;
}

}  // namespace spmscan
