// cli_fixture.hpp: a GoogleTest fixture that runs the real spmscan binary in a fresh directory.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern char** environ;

namespace spmscan::testing_cli {

namespace fs = std::filesystem;

/// What one run of the binary gave.
struct Outcome {
  int exit_code = -1;  ///< the exit status (128 + signal when killed)
  std::string out, err;
};

// A fresh directory per test for inputs and outputs.
class CliFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/spmscan-cli-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path file(const std::string& name) const { return dir_ / name; }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(file(name), std::ios::binary) << text;
    return file(name);
  }
  static std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }

  // Runs spmscan with `args`, stdin from `input`; stdout and stderr go to files, so a large
  // output cannot fill a pipe and stall the child.
  Outcome run(const std::vector<std::string>& args, const std::string& input = "") const {
    const fs::path in = write("stdin.txt", input), out = file("stdout.txt"),
                   err = file("stderr.txt");
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, in.c_str(), O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::vector<std::string> argv_s = {SPMSCAN_CLI};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_s)
      argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    Outcome r;
    const int rc = posix_spawn(&pid, SPMSCAN_CLI, &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) {
      ADD_FAILURE() << "posix_spawn " << SPMSCAN_CLI << ": " << rc;
      return r;
    }
    int status = 0;
    waitpid(pid, &status, 0);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = read(out);
    r.err = read(err);
    return r;
  }

  // A PNG file's bytes: the signature, and the width and height of its IHDR (big-endian, at
  // bytes 16 and 20).
  static void expect_png(const std::string& b, unsigned width, unsigned height) {
    ASSERT_GT(b.size(), 24u);
    EXPECT_EQ(b.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    auto be32 = [&](std::size_t i) {
      return (unsigned(static_cast<unsigned char>(b[i])) << 24) |
             (unsigned(static_cast<unsigned char>(b[i + 1])) << 16) |
             (unsigned(static_cast<unsigned char>(b[i + 2])) << 8) |
             unsigned(static_cast<unsigned char>(b[i + 3]));
    };
    EXPECT_EQ(be32(16), width);
    EXPECT_EQ(be32(20), height);
  }

  // An invalid input: exit 2 and exactly one line on stderr that holds every `part`.
  void expect_usage_error(const Outcome& r, const std::vector<std::string>& parts) const {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not one line: " << r.err;
    EXPECT_EQ(r.err.rfind("spmscan: ", 0), 0u) << r.err;
    for (const auto& p : parts)
      EXPECT_NE(r.err.find(p), std::string::npos) << p << " in " << r.err;
  }

  fs::path dir_;
};

}  // namespace spmscan::testing_cli
