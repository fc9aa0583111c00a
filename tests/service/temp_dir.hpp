// temp_dir.hpp: a fresh directory under /tmp for a test, removed afterwards, and a file reader.
#pragma once

#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace spmscan::test {

/// A fresh directory /tmp/spmscan-<tag>-XXXXXX, removed with everything in it at the end.
class TempDir {
 public:
  explicit TempDir(const std::string& tag = "test") {
    std::string tmpl = "/tmp/spmscan-" + tag + "-XXXXXX";
    path_ = ::mkdtemp(tmpl.data());
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  const std::string& path() const { return path_; }  ///< the directory

 private:
  std::string path_;
};

/// The whole file as bytes ("" when it cannot be read).
inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace spmscan::test
