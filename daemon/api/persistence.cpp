// persistence.cpp: atomic writes of tunables.json (temp file, fsync, rename, fsync of the dir).
#include "api/persistence.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "schema/json_guard.hpp"

namespace spmscan::api {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

ParamError io_error(const std::string& path, const std::string& what, int err) {
  return ParamError{"state_dir", path, "a writable directory", what + ": " + std::strerror(err)};
}

// Writes all of `text` to fd; false with errno set on failure.
bool write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// fsync of a directory, so that the rename itself survives a power cut.
void sync_dir(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

Persistence::Persistence(std::string state_dir)
    : dir_(std::move(state_dir)), path_(dir_ + "/tunables.json") {}

Result<json> Persistence::parse_text(std::string_view text) {
  auto parsed = schema::parse_json(text);
  if (!parsed)
    return ParamError{"tunables.json", "(not JSON)", "a JSON object", parsed.error().message};
  if (!parsed.value().is_object()) {
    return ParamError{"tunables.json", std::string("(") + parsed.value().type_name() + ")",
                      "a JSON object", "not a JSON object"};
  }
  return std::move(parsed.value());
}

void Persistence::load(std::vector<std::string>* warnings) {
  tunables_ = json::object();
  std::ifstream in(path_, std::ios::binary);
  if (!in) return;  // no file: nothing overridden
  std::ostringstream text;
  text << in.rdbuf();
  auto parsed = parse_text(text.str());
  if (parsed) {
    tunables_ = std::move(parsed.value());
    return;
  }
  const std::string problem = parsed.error().reason;
  // Keep the bad file for inspection, out of the way of the next save.
  const std::string bad = path_ + ".bad";
  std::error_code ec;
  fs::rename(path_, bad, ec);
  warnings->push_back(path_ + " is corrupt (" + problem + "); ignored" +
                      (ec ? ", and could not be renamed: " + ec.message() : ", kept as " + bad));
}

Result<bool> Persistence::save(json tunables) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) return ParamError{"state_dir", dir_, "a writable directory", ec.message()};
  const std::string text = tunables.dump(2) + "\n";
  const std::string tmp = path_ + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0640);
  if (fd < 0) return io_error(tmp, "cannot create", errno);
  if (!write_all(fd, text) || ::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    return io_error(tmp, "cannot write", err);
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    return io_error(tmp, "cannot close", err);
  }
  if (::rename(tmp.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    return io_error(path_, "cannot rename into place", err);
  }
  sync_dir(dir_);
  tunables_ = std::move(tunables);
  return true;
}

Result<bool> Persistence::merge(const json& patch) {
  json next = tunables_;
  next.merge_patch(patch);
  return save(std::move(next));
}

Result<bool> Persistence::reset() {
  if (::unlink(path_.c_str()) != 0 && errno != ENOENT) {
    return io_error(path_, "cannot remove", errno);
  }
  sync_dir(dir_);
  tunables_ = json::object();
  return true;
}

}  // namespace spmscan::api
