// test_output_page.cpp: the persisted-output page — its record round-trips, and a torn, flipped,
// foreign, short or out-of-range page is refused with its kind; the mapped file keeps the last
// record (and the clean flag) for the next process.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "engine/output_page.hpp"

namespace spmscan::engine_test {
namespace {

using engine::decode;
using engine::encode;
using engine::PageError;
using engine::PageRecord;

PageRecord sample_record() {
  PageRecord r;
  r.pid = 4242;
  r.boot = engine::this_boot_id();
  r.started_unix_ns = 1700000000123456789;
  r.heartbeat = 98765;
  r.mono_ns = 123456789012;
  r.unix_ns = 1700000100000000000;
  r.state = engine::State::kScanning;
  r.fault = engine::Fault::kNone;
  r.volts = {24.0, -117.0, 0.25};
  r.amplifier_enable = true;
  r.parked = false;
  r.clean = false;
  return r;
}

PageError kind_of(const std::array<std::uint8_t, engine::kOutputPageBytes>& page,
                  std::size_t size = engine::kOutputPageBytes) {
  const auto d = decode(page.data(), size);
  EXPECT_FALSE(d.ok()) << "accepted a page that should be refused";
  if (!d.ok()) {
    EXPECT_FALSE(d.error().message.empty());
  }
  return d.ok() ? PageError{} : d.error().kind;
}

TEST(OutputPage, RecordRoundTrips) {
  const PageRecord r = sample_record();
  const auto page = encode(r, 10);
  const auto d = decode(page.data(), page.size());
  ASSERT_TRUE(d.ok()) << d.error().message;
  const PageRecord& b = d.value();
  EXPECT_EQ(b.pid, r.pid);
  EXPECT_EQ(b.boot, r.boot);
  EXPECT_EQ(b.started_unix_ns, r.started_unix_ns);
  EXPECT_EQ(b.heartbeat, r.heartbeat);
  EXPECT_EQ(b.mono_ns, r.mono_ns);
  EXPECT_EQ(b.unix_ns, r.unix_ns);
  EXPECT_EQ(b.state, r.state);
  EXPECT_EQ(b.fault, r.fault);
  EXPECT_EQ(b.volts, r.volts);
  EXPECT_EQ(b.amplifier_enable, r.amplifier_enable);
  EXPECT_EQ(b.parked, r.parked);
  EXPECT_EQ(b.clean, r.clean);
}

TEST(OutputPage, OddSequenceIsATornWrite) {
  EXPECT_EQ(kind_of(encode(sample_record(), 11)), PageError::kTorn);
}

TEST(OutputPage, AnyFlippedByteOfTheRecordIsRefused) {
  const auto good = encode(sample_record(), 10);
  // Every byte past the header (magic, version, size, sequence) is covered by the CRC-32.
  for (std::size_t i = 16; i < 104; ++i) {
    auto page = good;
    page[i] ^= 0x10;
    EXPECT_EQ(kind_of(page), PageError::kChecksumMismatch) << "byte " << i;
  }
  auto page = good;
  page[104] ^= 0x01;  // the CRC itself
  EXPECT_EQ(kind_of(page), PageError::kChecksumMismatch);
}

TEST(OutputPage, ForeignMagicOrVersionIsRefused) {
  auto page = encode(sample_record(), 10);
  page[0] ^= 0xFF;
  EXPECT_EQ(kind_of(page), PageError::kBadMagic);
  page = encode(sample_record(), 10);
  page[4] = 2;  // version 2
  EXPECT_EQ(kind_of(page), PageError::kForeignVersion);
  page = encode(sample_record(), 10);
  page[6] = 64;  // another record size
  EXPECT_EQ(kind_of(page), PageError::kForeignVersion);
  std::array<std::uint8_t, engine::kOutputPageBytes> zeros{};
  EXPECT_EQ(kind_of(zeros), PageError::kBadMagic);
}

TEST(OutputPage, ShortInputIsRefused) {
  const auto page = encode(sample_record(), 10);
  EXPECT_EQ(kind_of(page, 0), PageError::kTooShort);
  EXPECT_EQ(kind_of(page, 111), PageError::kTooShort);
  EXPECT_EQ(decode(nullptr, 4096).error().kind, PageError::kTooShort);
  EXPECT_TRUE(decode(page.data(), 112).ok()) << "the record alone is enough";
}

TEST(OutputPage, NanInfiniteOrImplausibleValuesAreRefusedEvenWithAGoodChecksum) {
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity(), -2e5}) {
    for (int c = 0; c < 3; ++c) {
      PageRecord r = sample_record();
      r.volts[c] = bad;
      EXPECT_EQ(kind_of(encode(r, 10)), PageError::kOutOfRange) << bad << " on channel " << c;
    }
  }
  PageRecord r = sample_record();
  r.state = static_cast<engine::State>(200);
  EXPECT_EQ(kind_of(encode(r, 10)), PageError::kOutOfRange);
  r = sample_record();
  r.fault = static_cast<engine::Fault>(99);
  EXPECT_EQ(kind_of(encode(r, 10)), PageError::kOutOfRange);
}

/// A temporary directory, removed at the end.
struct TempDir {
  TempDir() {
    char tmpl[] = "/tmp/spmscan-page-XXXXXX";
    path = mkdtemp(tmpl);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  std::string file(const char* name) const { return (path / name).string(); }
  std::filesystem::path path;
};

engine::Status status_at(std::array<double, 3> v, std::uint64_t heartbeat) {
  engine::Status s;
  s.state = engine::State::kScanning;
  s.output_V = v;
  s.amplifier_enable = true;
  s.parked = false;
  s.heartbeat = heartbeat;
  return s;
}

TEST(OutputPage, TheMappedFileKeepsTheLastRecordForTheNextProcess) {
  TempDir dir;
  const std::string path = dir.file("state/outputs.page");  // the directory is created
  {
    engine::OutputPage page = engine::OutputPage::open(path);
    ASSERT_TRUE(page.mapped()) << page.error();
    EXPECT_FALSE(page.had_previous());
    page.begin(status_at({1, 2, 3}, 1));
    for (std::uint64_t k = 2; k <= 100; ++k)
      page.store(status_at({0.5 * static_cast<double>(k), -1.0 * static_cast<double>(k), 0}, k));
    // No close_clean(): as if the process died here (the mapping's stores are in the file).
  }
  EXPECT_EQ(std::filesystem::file_size(path), engine::kOutputPageBytes);
  {
    engine::OutputPage page = engine::OutputPage::open(path);
    ASSERT_TRUE(page.had_previous());
    ASSERT_TRUE(page.previous().ok()) << page.previous().error().message;
    const PageRecord& r = page.previous().value();
    EXPECT_FALSE(r.clean);
    EXPECT_EQ(r.heartbeat, 100u);
    EXPECT_EQ(r.volts, (std::array<double, 3>{50.0, -100.0, 0.0}));
    EXPECT_EQ(r.pid, static_cast<std::uint64_t>(getpid()));
    EXPECT_EQ(r.state, engine::State::kScanning);
    EXPECT_TRUE(engine::should_resume_outputs(r, engine::this_boot_id()));
    page.begin(status_at({0, 0, 0}, 1));
    engine::Status parked = status_at({0, 0, 0}, 7);
    parked.state = engine::State::kIdle;
    parked.parked = true;
    parked.amplifier_enable = false;
    page.close_clean(parked);
  }
  engine::OutputPage page = engine::OutputPage::open(path);
  ASSERT_TRUE(page.previous().ok()) << page.previous().error().message;
  EXPECT_TRUE(page.previous().value().clean);
  EXPECT_FALSE(engine::should_resume_outputs(page.previous().value(), engine::this_boot_id()));
}

TEST(OutputPage, ACorruptFileIsRefusedThenTakenOver) {
  TempDir dir;
  const std::string path = dir.file("outputs.page");
  std::ofstream(path) << "not a page";
  engine::OutputPage page = engine::OutputPage::open(path);
  ASSERT_TRUE(page.mapped()) << page.error();
  ASSERT_TRUE(page.had_previous());
  ASSERT_FALSE(page.previous().ok());
  EXPECT_EQ(page.previous().error().kind, PageError::kTooShort);
  page.begin(status_at({3, 4, 5}, 1));
  page.close_clean(status_at({3, 4, 5}, 2));
  const engine::OutputPage again = engine::OutputPage::open(path);
  ASSERT_TRUE(again.previous().ok()) << again.previous().error().message;
  EXPECT_EQ(again.previous().value().volts, (std::array<double, 3>{3, 4, 5}));
}

TEST(OutputPage, AnUnusablePathIsAnErrorNotACrash) {
  TempDir dir;
  std::filesystem::create_directory(dir.path / "outputs.page");  // a directory, not a file
  const engine::OutputPage page = engine::OutputPage::open(dir.file("outputs.page"));
  EXPECT_FALSE(page.mapped());
  EXPECT_FALSE(page.error().empty());
  engine::OutputPage p2 = engine::OutputPage::open(dir.file("outputs.page"));
  p2.begin(status_at({1, 1, 1}, 1));  // no-ops
  p2.store(status_at({1, 1, 1}, 2));
  p2.close_clean(status_at({1, 1, 1}, 3));
}

}  // namespace
}  // namespace spmscan::engine_test
