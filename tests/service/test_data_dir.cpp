// test_data_dir.cpp: the data directory's resolver on real files — escapes, links, names refused.
#include <cstdlib>
#include <fstream>
#include <string>

#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "api/data_dir.hpp"

namespace spmscan::api {
namespace {

struct Tree {
  Tree() {
    char name[] = "/tmp/spmscan-data-XXXXXX";
    top = ::mkdtemp(name);
    data = top + "/data";
    outside = top + "/outside";
    ::mkdir(outside.c_str(), 0700);
    std::ofstream(outside + "/secret") << "secret";
  }
  ~Tree() { std::system(("rm -rf '" + top + "'").c_str()); }
  std::string top, data, outside;
};

std::string read_fd(int fd) {
  std::string text;
  char buf[256];
  for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;)
    text.append(buf, static_cast<std::size_t>(n));
  return text;
}

/// Expects a refusal of `why` whose message names the client path; closes a wrongly opened fd.
void expect_refused(const DataFile& f, PathRefusal why, const std::string& shown) {
  if (f.fd >= 0) ::close(f.fd);
  EXPECT_EQ(static_cast<int>(f.refusal), static_cast<int>(why)) << f.error.message();
  EXPECT_FALSE(f.ok());
  EXPECT_NE(f.error.message().find(shown), std::string::npos) << f.error.message();
  EXPECT_NE(f.error.message().find("/path"), std::string::npos) << f.error.message();
}

class DataDirTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(dir.create()) << "creating " << t.data; }
  Tree t;
  DataDir dir{t.data};
};

TEST_F(DataDirTest, CreatedWithMode0750) {
  struct stat st {};
  ASSERT_EQ(::stat(t.data.c_str(), &st), 0);
  EXPECT_TRUE(S_ISDIR(st.st_mode));
  EXPECT_EQ(st.st_mode & 07777, 0750u);
  EXPECT_TRUE(dir.create()) << "an existing one is fine";
}

TEST_F(DataDirTest, AWorldWritableOrNonDirectoryDataDirIsRefused) {
  ::chmod(t.data.c_str(), 0777);
  auto r = dir.create();
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message().find("0777"), std::string::npos) << r.error().message();
  std::ofstream(t.top + "/file") << "x";
  EXPECT_FALSE(DataDir(t.top + "/file").create());
  EXPECT_FALSE(DataDir(t.top + "/file/sub").create());
}

TEST_F(DataDirTest, RelativeAndAbsoluteInsidePathsOpen) {
  DataFile f = dir.open("frame.bin", OpenMode::kCreate);
  ASSERT_TRUE(f.ok()) << f.error.message();
  ASSERT_EQ(::write(f.fd, "abc", 3), 3);
  ::close(f.fd);
  EXPECT_EQ(f.path, t.data + "/frame.bin");
  DataFile r = dir.open(t.data + "/frame.bin", OpenMode::kRead);
  ASSERT_TRUE(r.ok()) << r.error.message();
  EXPECT_EQ(read_fd(r.fd), "abc");
  ::close(r.fd);
  ::mkdir((t.data + "/sub").c_str(), 0750);
  DataFile s = dir.open("./sub//fit.json", OpenMode::kReplace);
  ASSERT_TRUE(s.ok()) << s.error.message();
  ::close(s.fd);
  struct stat st {};
  ASSERT_EQ(::stat((t.data + "/sub/fit.json").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);
}

TEST_F(DataDirTest, CreateRefusesAnExistingFileAndReplaceTruncatesIt) {
  std::ofstream(t.data + "/old") << "old contents";
  expect_refused(dir.open("old", OpenMode::kCreate), PathRefusal::kExists, "old");
  DataFile f = dir.open("old", OpenMode::kReplace);
  ASSERT_TRUE(f.ok()) << f.error.message();
  ::close(f.fd);
  struct stat st {};
  ::stat((t.data + "/old").c_str(), &st);
  EXPECT_EQ(st.st_size, 0);
}

TEST_F(DataDirTest, DotDotEscapesAreRefused) {
  expect_refused(dir.open("../outside/secret", OpenMode::kRead), PathRefusal::kEscapes,
                 "../outside/secret");
  expect_refused(dir.open("sub/../../x", OpenMode::kCreate), PathRefusal::kEscapes, "sub/../../x");
  expect_refused(dir.open("..", OpenMode::kRead), PathRefusal::kEscapes, "\"..\"");
}

TEST_F(DataDirTest, AbsolutePathsOutsideAreRefused) {
  expect_refused(dir.open(t.outside + "/secret", OpenMode::kRead), PathRefusal::kEscapes,
                 t.outside + "/secret");
  expect_refused(dir.open("/etc/passwd", OpenMode::kRead), PathRefusal::kEscapes, "/etc/passwd");
  // A sibling whose name starts with the data directory's is outside too.
  ::mkdir((t.data + "2").c_str(), 0700);
  expect_refused(dir.open(t.data + "2/x", OpenMode::kCreate), PathRefusal::kEscapes,
                 t.data + "2/x");
  expect_refused(dir.open(t.data, OpenMode::kRead), PathRefusal::kEscapes, t.data);
  expect_refused(dir.open(t.data + "/", OpenMode::kRead), PathRefusal::kEmpty, t.data + "/");
}

TEST_F(DataDirTest, AFinalSymlinkIsRefusedEvenToCreateOrReplace) {
  ASSERT_EQ(::symlink((t.outside + "/secret").c_str(), (t.data + "/link").c_str()), 0);
  expect_refused(dir.open("link", OpenMode::kRead), PathRefusal::kSymlink, "link");
  expect_refused(dir.open("link", OpenMode::kReplace), PathRefusal::kSymlink, "link");
  // A dangling link: O_CREAT would otherwise create its target outside.
  ASSERT_EQ(::symlink((t.outside + "/new").c_str(), (t.data + "/dangling").c_str()), 0);
  DataFile f = dir.open("dangling", OpenMode::kCreate);
  if (f.fd >= 0) ::close(f.fd);
  EXPECT_FALSE(f.ok());
  EXPECT_NE(::access((t.outside + "/new").c_str(), F_OK), 0) << "nothing created outside";
  std::ifstream in(t.outside + "/secret");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(text, "secret") << "not truncated";
}

TEST_F(DataDirTest, AParentSymlinkPointingOutsideIsRefused) {
  ASSERT_EQ(::symlink(t.outside.c_str(), (t.data + "/out").c_str()), 0);
  expect_refused(dir.open("out/secret", OpenMode::kRead), PathRefusal::kSymlink, "out/secret");
  expect_refused(dir.open(t.data + "/out/new", OpenMode::kCreate), PathRefusal::kSymlink,
                 t.data + "/out/new");
  EXPECT_NE(::access((t.outside + "/new").c_str(), F_OK), 0);
}

TEST_F(DataDirTest, NulBytesOverlongNamesEmptyPathsAndMissingParentsAreRefused) {
  expect_refused(dir.open(std::string("a\0b", 3), OpenMode::kCreate), PathRefusal::kNulByte,
                 "a\\0b");
  expect_refused(dir.open(std::string(kMaxNameBytes + 1, 'n'), OpenMode::kCreate),
                 PathRefusal::kTooLong, "nnnn");
  expect_refused(dir.open(std::string(kMaxClientPathBytes + 1, 'p'), OpenMode::kCreate),
                 PathRefusal::kTooLong, "pppp");
  expect_refused(dir.open("", OpenMode::kCreate), PathRefusal::kEmpty, "\"\"");
  expect_refused(dir.open("./", OpenMode::kCreate), PathRefusal::kEmpty, "./");
  expect_refused(dir.open("nodir/x", OpenMode::kCreate), PathRefusal::kMissing, "nodir/x");
  expect_refused(dir.open("absent", OpenMode::kRead), PathRefusal::kMissing, "absent");
}

TEST_F(DataDirTest, DirectoriesAndFifosAreNotRegularFiles) {
  ::mkdir((t.data + "/d").c_str(), 0750);
  expect_refused(dir.open("d", OpenMode::kRead), PathRefusal::kNotRegular, "d");
  ASSERT_EQ(::mkfifo((t.data + "/fifo").c_str(), 0600), 0);
  expect_refused(dir.open("fifo", OpenMode::kRead), PathRefusal::kNotRegular, "fifo");
}

}  // namespace
}  // namespace spmscan::api
