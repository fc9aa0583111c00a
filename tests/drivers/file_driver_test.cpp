// file_driver_test.cpp: the file driver's CSV and binary files read back equal to what was written.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <chrono>
#include <cmath>
#include <fstream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "blocks.hpp"
#include "drivers/file_driver.hpp"
#include "drivers/record_file.hpp"

namespace spmscan {
namespace {

using nlohmann::json;

// Writes `blocks` blocks of n samples through a file driver, then reads the file back.
RecordFile write_and_read(const std::string& path, const std::string& format, int blocks,
                          std::size_t n) {
  FileDriver d;
  const auto info =
      d.configure(json{{"path", path}, {"format", format}, {"fifo_samples", 1 << 16}}, 1e6);
  EXPECT_TRUE(info.ok()) << (info.ok() ? "" : info.error().message());
  EXPECT_EQ(d.activate(), DriverCode::kOk) << d.last_error();
  for (int k = 0; k < blocks; ++k) {
    test::BlockData b(k * n, n, 1e6);
    const DriverCode c = d.write(b.block);
    EXPECT_TRUE(c == DriverCode::kOk || c == DriverCode::kUnderrun) << driver_code_text(c);
  }
  EXPECT_EQ(d.deactivate(), DriverCode::kOk) << d.last_error();
  return read_record_file(path);
}

void expect_equal_to_blocks(const RecordFile& f, int blocks, std::size_t n) {
  ASSERT_EQ(f.records.size(), blocks * n);
  for (int k = 0; k < blocks; ++k) {
    test::BlockData b(k * n, n, 1e6);
    for (std::size_t i = 0; i < n; ++i) {
      const Record& r = f.records[k * n + i];
      ASSERT_EQ(r.sample, k * n + i);
      ASSERT_EQ(r.x_V, b.volts[0][i]);
      ASSERT_EQ(r.y_V, b.volts[1][i]);
      ASSERT_EQ(r.z_V, b.volts[2][i]);
      ASSERT_EQ(r.target_x_nm, b.target_x[i]);
      ASSERT_EQ(r.target_y_nm, b.target_y[i]);
      ASSERT_EQ(r.line, b.tags[i].line);
      ASSERT_EQ(r.pixel, b.tags[i].pixel);
      ASSERT_EQ(r.flags, b.tags[i].flags);
      ASSERT_EQ(r.enable, b.block.amplifier_enable ? 1 : 0);
      ASSERT_TRUE(std::isnan(r.true_x_nm) && std::isnan(r.true_y_nm));
    }
  }
}

TEST(FileDriver, CsvReadsBackEqual) {
  test::TempDir dir;
  const std::string path = dir.file("out.csv");
  const RecordFile f = write_and_read(path, "csv", 20, 250);
  EXPECT_EQ(f.sample_rate_hz, 0.0);
  EXPECT_FALSE(f.has_true_position);
  expect_equal_to_blocks(f, 20, 250);
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "sample,x_V,y_V,z_V,enable,target_x_nm,target_y_nm,line,pixel,flags");
}

TEST(FileDriver, BinaryReadsBackEqualWithItsHeader) {
  test::TempDir dir;
  const std::string path = dir.file("out.bin");
  const RecordFile f = write_and_read(path, "binary", 20, 250);
  EXPECT_EQ(f.sample_rate_hz, 1e6);
  EXPECT_FALSE(f.has_true_position);
  expect_equal_to_blocks(f, 20, 250);
  struct stat st {};
  ASSERT_EQ(stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_size, 32 + 80 * 20 * 250);
}

// The documented byte layout, checked on one record by hand.
TEST(RecordFormat, BinaryLayoutIsTheDocumentedLittleEndianOne) {
  Record r;
  r.sample = 0x0102030405060708ull;
  r.x_V = 1.5;
  r.true_y_nm = -2.0;
  r.line = 0x11223344u;
  r.pixel = kNoPixel;
  r.flags = 0xABCD;
  r.enable = 1;
  std::array<std::byte, record_format::kRecordBytes> b;
  b.fill(std::byte{0xEE});
  record_format::encode(r, b);
  auto u8 = [&b](std::size_t i) { return std::to_integer<unsigned>(b[i]); };
  EXPECT_EQ(u8(0), 0x08u);
  EXPECT_EQ(u8(7), 0x01u);
  EXPECT_EQ(u8(15), 0x3Fu);  // 1.5 = 0x3FF8000000000000, top byte at 8 + 7
  EXPECT_EQ(u8(14), 0xF8u);
  EXPECT_EQ(u8(63), 0xC0u);  // -2.0 = 0xC000000000000000 at 56
  EXPECT_EQ(u8(64), 0x44u);
  EXPECT_EQ(u8(67), 0x11u);
  EXPECT_EQ(u8(68), 0xFFu);
  EXPECT_EQ(u8(72), 0xCDu);
  EXPECT_EQ(u8(73), 0xABu);
  EXPECT_EQ(u8(74), 1u);
  for (std::size_t i = 75; i < 80; ++i)
    EXPECT_EQ(u8(i), 0u);
  EXPECT_EQ(record_format::decode(b), r);
}

TEST(FileDriver, AnUnwritablePathFailsActivateSayingWhy) {
  test::TempDir dir;
  const std::string path = dir.file("sub");
  ASSERT_EQ(mkdir(path.c_str(), 0700), 0);
  FileDriver d;
  ASSERT_TRUE(d.configure(json{{"path", path + "/x.csv"}}, 1000.0).ok());
  ASSERT_EQ(rmdir(path.c_str()), 0);  // gone between configure and activate
  EXPECT_EQ(d.activate(), DriverCode::kDeviceError);
  EXPECT_NE(d.last_error().find("cannot create"), std::string::npos) << d.last_error();
  test::BlockData b(0, 10, 1000.0);
  EXPECT_EQ(d.write(b.block), DriverCode::kNotActive);
}

TEST(FileDriver, ADiskFullIsLatchedAsADeviceError) {
  FileDriver d;
  ASSERT_TRUE(d.configure(json{{"path", "/dev/full"}, {"format", "binary"}}, 1e6).ok());
  ASSERT_EQ(d.activate(), DriverCode::kOk);
  DriverCode last = DriverCode::kOk;
  // stdio buffers, so the failure shows once a buffer's worth was flushed; wait for it.
  for (std::uint64_t k = 0; k < 100000 && last != DriverCode::kDeviceError; ++k) {
    test::BlockData b(k * 100, 100, 1e6);
    last = d.write(b.block);
    if (last != DriverCode::kDeviceError)
      std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
  EXPECT_EQ(last, DriverCode::kDeviceError);
  EXPECT_NE(d.last_error().find("No space left"), std::string::npos) << d.last_error();
  EXPECT_EQ(d.deactivate(), DriverCode::kDeviceError);
}

}  // namespace
}  // namespace spmscan
