// output_page.hpp: the persisted-output page — the RT thread's last outputs and state in a
// memory-mapped file that survives a crash of the process, and its pure decoder.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>

#include "engine/status.hpp"

namespace spmscan::engine {

/// The page's file name inside the state directory.
inline constexpr const char* kOutputPageFile = "outputs.page";
/// The file's size: one page; the record sits at its start.
inline constexpr std::size_t kOutputPageBytes = 4096;
inline constexpr std::uint32_t kOutputPageMagic = 0x50474F53;  ///< "SOGP" little-endian
inline constexpr std::uint16_t kOutputPageVersion = 1;         ///< the layout below
/// Largest |volts| a record may hold: beyond any amplifier input (the config allows ±1e4 V).
inline constexpr double kOutputPageMaxVolts = 1e5;

/// What one record says (decoded, checked).
struct PageRecord {
  std::uint64_t pid = 0;                ///< the writing process
  std::array<std::uint8_t, 16> boot{};  ///< its boot id (/proc/sys/kernel/random/boot_id)
  std::int64_t started_unix_ns = 0;     ///< when it opened the page (CLOCK_REALTIME)
  std::uint64_t heartbeat = 0;          ///< its RT period of the record
  std::int64_t mono_ns = 0;             ///< CLOCK_MONOTONIC of the record
  std::int64_t unix_ns = 0;             ///< CLOCK_REALTIME of the record
  State state = State::kIdle;           ///< the engine's state then
  Fault fault = Fault::kNone;           ///< its latched fault
  std::array<double, 3> volts{};        ///< X, Y, Z output
  bool amplifier_enable = false;        ///< the enable output
  bool parked = true;                   ///< every output at park
  bool clean = false;                   ///< written by an orderly shutdown (the last record)
};

/// Why a page was refused.
enum class PageError : std::uint8_t {
  kTooShort,          ///< fewer bytes than one record
  kBadMagic,          ///< not an output page
  kForeignVersion,    ///< another layout version or record size
  kTorn,              ///< the sequence is odd: the writer stopped inside a record
  kChecksumMismatch,  ///< the bytes do not match their CRC-32
  kOutOfRange,        ///< NaN, infinite or implausible values, unknown state or fault
};
const char* page_error_name(PageError e);  ///< "too short", "bad magic", …

/// A refusal: its kind and a message with the detail.
struct PageFailure {
  PageError kind;
  std::string message;
};

/// The outcome of decode(): a record, or the refusal with its kind (a Result with a typed error).
class PageResult {
 public:
  PageResult(PageRecord r) : ok_(true), record_(r) {}                // NOLINT: implicit
  PageResult(PageFailure f) : ok_(false), failure_(std::move(f)) {}  // NOLINT: implicit
  PageResult() : PageResult(PageFailure{PageError::kTooShort, "no page"}) {}
  bool ok() const { return ok_; }                        ///< a record was decoded
  explicit operator bool() const { return ok_; }         ///< same as ok()
  const PageRecord& value() const { return record_; }    ///< the record (ok() only)
  const PageFailure& error() const { return failure_; }  ///< the refusal (!ok() only)

 private:
  bool ok_;
  PageRecord record_{};
  PageFailure failure_{PageError::kTooShort, {}};
};

/// Decodes and checks a page's bytes; never trusts them: every field is checked. Pure.
PageResult decode(const void* data, std::size_t size);

/// The bytes of a record (what OutputPage writes), for tests and the fuzz seeds.
std::array<std::uint8_t, kOutputPageBytes> encode(const PageRecord& r, std::uint64_t sequence);

/// This boot's id (16 bytes of /proc/sys/kernel/random/boot_id), zeros when unreadable.
std::array<std::uint8_t, 16> this_boot_id();

/// Whether a restart should start from the record's outputs: when they were not parked and the
/// record is of this boot (after a reboot the hardware restarted from its own power-on values).
bool should_resume_outputs(const PageRecord& r, const std::array<std::uint8_t, 16>& boot);

/// The page file, mapped MAP_SHARED: store() is plain stores into the mapping (no allocation,
/// lock or system call but the vDSO clock), so the kernel's page cache keeps the last record
/// when the process dies; close() syncs it.
class OutputPage {
 public:
  /// Opens (creating it, and the directory, when missing), sizes it to one page and maps it;
  /// the bytes it held before are read first into previous(). No record is written until
  /// begin(), so an engine made and dropped unstarted leaves the previous record. Non-RT.
  static OutputPage open(const std::string& path);
  OutputPage() = default;
  OutputPage(const OutputPage&) = delete;
  OutputPage& operator=(const OutputPage&) = delete;
  OutputPage(OutputPage&& o) noexcept;
  OutputPage& operator=(OutputPage&& o) noexcept;
  ~OutputPage();

  bool mapped() const { return base_ != nullptr; }     ///< open succeeded
  const std::string& error() const { return error_; }  ///< why open failed
  const std::string& path() const { return path_; }    ///< the file
  /// What the file held before this process: absent (a new file), or its decoding.
  bool had_previous() const { return had_previous_; }
  const PageResult& previous() const { return previous_; }

  /// Takes the page for this process (pid, boot id, start time) and writes the first record.
  void begin(const Status& s);
  /// One record from the status (RT thread, every period): seqlock-style, odd while writing.
  void store(const Status& s) noexcept;
  /// The last record with the clean flag, then msync (non-RT, after the RT thread stopped).
  void close_clean(const Status& s);

 private:
  void write(const Status& s, bool clean) noexcept;
  void release();

  std::string path_, error_;
  int fd_ = -1;
  void* base_ = nullptr;
  bool had_previous_ = false, begun_ = false;
  PageResult previous_{};
  std::uint64_t seq_ = 0;
  PageRecord self_{};
};

}  // namespace spmscan::engine
