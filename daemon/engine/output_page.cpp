// output_page.cpp: the persisted-output page's layout, its decoder and its mapped writer.
#include "engine/output_page.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <boost/crc.hpp>

#include "rt/clock.hpp"

namespace spmscan::engine {
namespace {

/// The record at the start of the page (native byte order; the version names the layout).
struct Layout {
  std::uint32_t magic;
  std::uint16_t version;
  std::uint16_t size;      // sizeof(Layout)
  std::uint64_t sequence;  // odd while a record is being written
  std::uint64_t pid;
  std::uint8_t boot[16];
  std::int64_t started_unix_ns;
  std::uint64_t heartbeat;
  std::int64_t mono_ns;
  std::int64_t unix_ns;
  double volts[3];
  std::uint8_t state, fault, amplifier_enable, parked, clean, pad[3];
  std::uint32_t crc;  // CRC-32 of every byte before it
  std::uint32_t pad2;
};
static_assert(sizeof(Layout) == 112 && sizeof(Layout) <= kOutputPageBytes);
static_assert(std::is_trivially_copyable_v<Layout>);
constexpr std::size_t kHeaderBytes = offsetof(Layout, pid);  // magic … sequence

// The last enumerators: a decoded byte beyond them is no state or fault of this build.
constexpr auto kLastState = static_cast<std::uint8_t>(State::kFault);
constexpr auto kLastFault = static_cast<std::uint8_t>(Fault::kHceRange);

std::uint32_t crc_of(const Layout& l) {
  boost::crc_32_type crc;
  crc.process_bytes(&l, offsetof(Layout, crc));
  return crc.checksum();
}

Layout layout_of(const PageRecord& r, std::uint64_t sequence) {
  Layout l{};
  l.magic = kOutputPageMagic;
  l.version = kOutputPageVersion;
  l.size = sizeof(Layout);
  l.sequence = sequence;
  l.pid = r.pid;
  std::memcpy(l.boot, r.boot.data(), sizeof l.boot);
  l.started_unix_ns = r.started_unix_ns;
  l.heartbeat = r.heartbeat;
  l.mono_ns = r.mono_ns;
  l.unix_ns = r.unix_ns;
  for (int c = 0; c < 3; ++c)
    l.volts[c] = r.volts[c];
  l.state = static_cast<std::uint8_t>(r.state);
  l.fault = static_cast<std::uint8_t>(r.fault);
  l.amplifier_enable = r.amplifier_enable;
  l.parked = r.parked;
  l.clean = r.clean;
  l.crc = crc_of(l);
  return l;
}

PageFailure fail(PageError k, std::string detail) {
  return {k, std::string(page_error_name(k)) + ": " + std::move(detail)};
}

bool is_flag(std::uint8_t b) {
  return b <= 1;
}

std::array<std::uint8_t, 16> read_boot_id() {
  std::array<std::uint8_t, 16> id{};
  std::ifstream in("/proc/sys/kernel/random/boot_id");
  std::string text;
  if (!std::getline(in, text)) return id;
  std::size_t k = 0;
  for (std::size_t i = 0; i + 1 < text.size() && k < id.size(); ++i) {
    if (text[i] == '-') continue;
    const auto hex = [](char ch) {
      return ch >= 'a' ? ch - 'a' + 10 : ch >= 'A' ? ch - 'A' + 10 : ch - '0';
    };
    id[k++] = static_cast<std::uint8_t>(hex(text[i]) * 16 + hex(text[i + 1]));
    ++i;
  }
  return id;
}

}  // namespace

const char* page_error_name(PageError e) {
  switch (e) {
    case PageError::kTooShort:
      return "too short";
    case PageError::kBadMagic:
      return "bad magic";
    case PageError::kForeignVersion:
      return "foreign version";
    case PageError::kTorn:
      return "torn write";
    case PageError::kChecksumMismatch:
      return "checksum mismatch";
    case PageError::kOutOfRange:
      return "values out of range";
  }
  return "unknown";
}

PageResult decode(const void* data, std::size_t size) {
  if (data == nullptr || size < sizeof(Layout)) {
    return fail(PageError::kTooShort,
                std::to_string(size) + " bytes, a record needs " + std::to_string(sizeof(Layout)));
  }
  Layout l;
  std::memcpy(&l, data, sizeof l);
  if (l.magic != kOutputPageMagic) return fail(PageError::kBadMagic, "not an spmscand output page");
  if (l.version != kOutputPageVersion || l.size != sizeof(Layout)) {
    return fail(PageError::kForeignVersion,
                "version " + std::to_string(l.version) + " with " + std::to_string(l.size) +
                    "-byte records; this build reads version " +
                    std::to_string(kOutputPageVersion) + " with " + std::to_string(sizeof(Layout)));
  }
  if (l.sequence % 2 != 0) {
    return fail(PageError::kTorn, "sequence " + std::to_string(l.sequence) +
                                      " is odd: the writer stopped inside a record");
  }
  if (crc_of(l) != l.crc) return fail(PageError::kChecksumMismatch, "the record's CRC-32 differs");
  for (int c = 0; c < 3; ++c) {
    if (!std::isfinite(l.volts[c]) || std::abs(l.volts[c]) > kOutputPageMaxVolts) {
      return fail(PageError::kOutOfRange, std::string("channel ") + "xyz"[c] + " volts " +
                                              std::to_string(l.volts[c]) + " (allowed ±1e5 V)");
    }
  }
  if (l.state > kLastState || l.fault > kLastFault)
    return fail(PageError::kOutOfRange, "unknown state or fault code");
  if (!is_flag(l.amplifier_enable) || !is_flag(l.parked) || !is_flag(l.clean))
    return fail(PageError::kOutOfRange, "a flag byte is neither 0 nor 1");
  PageRecord r;
  r.pid = l.pid;
  std::memcpy(r.boot.data(), l.boot, sizeof l.boot);
  r.started_unix_ns = l.started_unix_ns;
  r.heartbeat = l.heartbeat;
  r.mono_ns = l.mono_ns;
  r.unix_ns = l.unix_ns;
  for (int c = 0; c < 3; ++c)
    r.volts[c] = l.volts[c];
  r.state = static_cast<State>(l.state);
  r.fault = static_cast<Fault>(l.fault);
  r.amplifier_enable = l.amplifier_enable;
  r.parked = l.parked;
  r.clean = l.clean;
  return r;
}

std::array<std::uint8_t, kOutputPageBytes> encode(const PageRecord& r, std::uint64_t sequence) {
  std::array<std::uint8_t, kOutputPageBytes> page{};
  const Layout l = layout_of(r, sequence);
  std::memcpy(page.data(), &l, sizeof l);
  return page;
}

std::array<std::uint8_t, 16> this_boot_id() {
  static const std::array<std::uint8_t, 16> id = read_boot_id();  // read once
  return id;
}
bool should_resume_outputs(const PageRecord& r, const std::array<std::uint8_t, 16>& boot) {
  return !r.parked && r.boot == boot;
}

OutputPage OutputPage::open(const std::string& path) {
  OutputPage p;
  p.path_ = path;
  std::error_code ec;
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  p.fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (p.fd_ < 0) {
    p.error_ = path + ": " + std::strerror(errno);
    return p;
  }
  struct stat st {};
  if (fstat(p.fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    p.error_ = path + ": not a regular file";
    p.release();
    return p;
  }
  if (st.st_size > 0) {
    std::array<std::uint8_t, kOutputPageBytes> buf{};
    const ssize_t n = pread(p.fd_, buf.data(), buf.size(), 0);
    p.had_previous_ = true;
    p.previous_ = n < 0 ? PageResult(fail(PageError::kTooShort, std::strerror(errno)))
                        : decode(buf.data(), static_cast<std::size_t>(n));
  }
  // The page itself: one page, mapped now (the previous bytes stay until begin()).
  if (ftruncate(p.fd_, kOutputPageBytes) != 0) {
    p.error_ = path + ": " + std::strerror(errno);
    p.release();
    return p;
  }
  void* m =
      mmap(nullptr, kOutputPageBytes, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_POPULATE, p.fd_, 0);
  if (m == MAP_FAILED) {
    p.error_ = path + ": mmap: " + std::strerror(errno);
    p.release();
    return p;
  }
  p.base_ = m;
  return p;
}

OutputPage::OutputPage(OutputPage&& o) noexcept {
  *this = std::move(o);
}

OutputPage& OutputPage::operator=(OutputPage&& o) noexcept {
  if (this == &o) return *this;
  release();
  path_ = std::move(o.path_);
  error_ = std::move(o.error_);
  fd_ = std::exchange(o.fd_, -1);
  base_ = std::exchange(o.base_, nullptr);
  had_previous_ = o.had_previous_;
  begun_ = o.begun_;
  previous_ = o.previous_;
  seq_ = o.seq_;
  self_ = o.self_;
  return *this;
}

OutputPage::~OutputPage() {
  release();
}

void OutputPage::release() {
  if (base_ != nullptr) munmap(base_, kOutputPageBytes);
  if (fd_ >= 0) ::close(fd_);
  base_ = nullptr;
  fd_ = -1;
}

void OutputPage::begin(const Status& s) {
  if (base_ == nullptr || begun_) return;
  begun_ = true;
  self_ = PageRecord{};
  self_.pid = static_cast<std::uint64_t>(getpid());
  self_.boot = this_boot_id();
  self_.started_unix_ns = rt::now_ns(CLOCK_REALTIME);
  const Layout first = layout_of(self_, 0);
  std::memcpy(base_, &first, kHeaderBytes);  // magic, version, size, sequence 0
  write(s, false);
}

void OutputPage::store(const Status& s) noexcept {
  if (base_ != nullptr) write(s, false);
}

void OutputPage::close_clean(const Status& s) {
  if (base_ == nullptr) return;
  write(s, true);
  msync(base_, kOutputPageBytes, MS_SYNC);
}

void OutputPage::write(const Status& s, bool clean) noexcept {
  PageRecord r = self_;
  r.heartbeat = s.heartbeat;
  r.mono_ns = rt::now_ns(CLOCK_MONOTONIC);  // the vDSO: no system call
  r.unix_ns = rt::now_ns(CLOCK_REALTIME);
  r.state = s.state;
  r.fault = s.fault;
  r.volts = s.output_V;
  r.amplifier_enable = s.amplifier_enable;
  r.parked = s.parked;
  r.clean = clean;
  const Layout l = layout_of(r, seq_ + 2);
  auto* bytes = static_cast<unsigned char*>(base_);
  std::atomic_ref<std::uint64_t> seq(*reinterpret_cast<std::uint64_t*>(bytes + 8));
  seq.store(seq_ + 1, std::memory_order_relaxed);  // odd: a record is being written
  std::atomic_thread_fence(std::memory_order_release);
  std::memcpy(bytes + kHeaderBytes, reinterpret_cast<const unsigned char*>(&l) + kHeaderBytes,
              sizeof l - kHeaderBytes);
  seq_ += 2;
  seq.store(seq_, std::memory_order_release);  // even: complete
}

}  // namespace spmscan::engine
