// replay.cpp: every corpus file of one fuzz target fed once through its LLVMFuzzerTestOneInput,
// built by the ordinary compiler as an ordinary function — the fuzzers' findings as CI tests.
// A crash kills the process and fails the test; that is the point.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;

// The regular files directly in `dir`, sorted (none when it does not exist).
std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.is_regular_file()) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Feeds each file once; the count of inputs run.
std::size_t replay(const std::vector<fs::path>& files) {
  std::size_t n = 0;
  for (const fs::path& f : files) {
    std::ifstream in(f, std::ios::binary);
    EXPECT_TRUE(in) << "cannot read " << f;
    const std::string bytes{std::istreambuf_iterator<char>(in), {}};
    SCOPED_TRACE(f.string());
    std::fprintf(stderr, "replay %s (%zu bytes)\n", f.c_str(), bytes.size());
    EXPECT_EQ(
        LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()),
        0);
    ++n;
  }
  return n;
}

}  // namespace

// The seed corpus and what the fuzzers added to it: inputs that must run cleanly.
TEST(FuzzReplay, Corpus) {
  const auto files = files_in(SPMSCAN_FUZZ_CORPUS);
  ASSERT_FALSE(files.empty()) << "no corpus in " << SPMSCAN_FUZZ_CORPUS;
  EXPECT_EQ(replay(files), files.size());
}

// The inputs that crashed the code once (corpus/<target>/regressions/, and the ones too big to
// commit, written by fuzz/gen_regressions.sh at build time).
TEST(FuzzReplay, Regressions) {
  auto files = files_in(fs::path(SPMSCAN_FUZZ_CORPUS) / "regressions");
  const auto generated = files_in(SPMSCAN_FUZZ_GENERATED);
  files.insert(files.end(), generated.begin(), generated.end());
  // Every target has regression inputs: none found means a wrong path, not a pass.
  ASSERT_FALSE(files.empty()) << "no regression inputs in " << SPMSCAN_FUZZ_CORPUS
                              << "/regressions nor " << SPMSCAN_FUZZ_GENERATED;
  EXPECT_EQ(replay(files), files.size());
}
