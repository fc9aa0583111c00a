// data_dir.cpp: the one directory clients may name files in — path resolution and safe opening.
#include "api/data_dir.hpp"

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <system_error>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace spmscan::api {

namespace {

constexpr const char* kAllowed = "a path relative to the data directory, or absolute inside it";

std::string octal(unsigned mode) {
  char text[16];
  std::snprintf(text, sizeof text, "0%o", mode);
  return text;
}

/// A client path as it may be printed (a NUL shown as \0).
std::string printable(const std::string& p) {
  std::string out;
  for (const char c : p) {
    if (c == '\0') {
      out += "\\0";
    } else {
      out += c;
    }
  }
  return "\"" + out + "\"";
}

/// The realpath of `p`, or "" when it has none.
std::string real_path(const std::string& p) {
  std::unique_ptr<char, decltype(&std::free)> r(::realpath(p.c_str(), nullptr), &std::free);
  return r ? std::string(r.get()) : std::string();
}

/// `p` split at '/', without empty and "." components.
std::vector<std::string> components(const std::string& p) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= p.size()) {
    const std::size_t end = std::min(p.find('/', start), p.size());
    std::string c = p.substr(start, end - start);
    if (!c.empty() && c != ".") out.push_back(std::move(c));
    start = end + 1;
  }
  return out;
}

/// A file descriptor closed at scope exit unless released.
struct Fd {
  int fd = -1;
  explicit Fd(int f) : fd(f) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
  int release() { return std::exchange(fd, -1); }
};

}  // namespace

Result<bool> DataDir::create(uid_t owner, gid_t group) const {
  const std::string value = "\"" + dir_ + "\"";
  if (dir_.empty()) return ParamError{"/data_dir", value, "a directory path", "empty"};
  struct stat st {};
  if (::stat(dir_.c_str(), &st) != 0) {
    std::error_code ec;
    const std::filesystem::path parent = std::filesystem::path(dir_).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    if (::mkdir(dir_.c_str(), 0750) != 0 && errno != EEXIST) {
      return ParamError{"/data_dir", value, "a directory the daemon may create",
                        "mkdir " + dir_ + ": " + std::strerror(errno)};
    }
    ::chmod(dir_.c_str(), 0750);  // whatever the umask
    if (::stat(dir_.c_str(), &st) != 0) {
      return ParamError{"/data_dir", value, "a directory the daemon may create",
                        "stat " + dir_ + ": " + std::strerror(errno)};
    }
  }
  if (!S_ISDIR(st.st_mode)) {
    return ParamError{"/data_dir", value, "a directory", dir_ + " is not a directory"};
  }
  if ((st.st_mode & S_IWOTH) != 0) {
    return ParamError{"/data_dir", value, "a directory others cannot write to (e.g. 0750)",
                      dir_ + " has mode " + octal(st.st_mode & 07777)};
  }
  if ((owner != static_cast<uid_t>(-1) || group != static_cast<gid_t>(-1)) &&
      ::chown(dir_.c_str(), owner, group) != 0) {
    return ParamError{"/data_dir", value, "a directory the daemon may give to run_as_user",
                      "chown " + dir_ + ": " + std::strerror(errno)};
  }
  return true;
}

DataFile DataDir::open(const std::string& client_path, OpenMode mode,
                       const std::string& field) const {
  DataFile out;
  const auto refuse = [&](PathRefusal why, const std::string& reason) {
    out.refusal = why;
    out.error = ParamError{field, printable(client_path), kAllowed + (" " + dir_), reason};
    return out;
  };
  if (client_path.find('\0') != std::string::npos) {
    return refuse(PathRefusal::kNulByte, "the path holds a NUL byte");
  }
  if (client_path.size() > kMaxClientPathBytes) {
    return refuse(PathRefusal::kTooLong,
                  "longer than " + std::to_string(kMaxClientPathBytes) + " bytes");
  }
  const std::string root = real_path(dir_);
  if (root.empty()) return refuse(PathRefusal::kMissing, "the data directory does not exist");

  std::string relative = client_path;
  if (!client_path.empty() && client_path.front() == '/') {
    // Absolute: it must lie in the data directory, as configured or as resolved.
    bool inside = false;
    for (const std::string& base : {dir_, root}) {
      const std::string prefix = base.back() == '/' ? base : base + "/";
      if (client_path.compare(0, prefix.size(), prefix) == 0) {
        relative = client_path.substr(prefix.size());
        inside = true;
        break;
      }
    }
    if (!inside) return refuse(PathRefusal::kEscapes, "outside the data directory");
  }
  const std::vector<std::string> parts = components(relative);
  if (parts.empty()) return refuse(PathRefusal::kEmpty, "it names no file");
  for (const std::string& c : parts) {
    if (c == "..")
      return refuse(PathRefusal::kEscapes, "\"..\" may lead out of the data directory");
    if (c.size() > kMaxNameBytes) {
      return refuse(PathRefusal::kTooLong,
                    "a component is longer than " + std::to_string(kMaxNameBytes) + " bytes");
    }
  }

  // Walk from the directory's own descriptor, never following a link.
  Fd dir(::open(root.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (dir.fd < 0) return refuse(PathRefusal::kSystem, root + ": " + std::strerror(errno));
  std::string where = root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    where += "/" + parts[i];
    const int next =
        ::openat(dir.fd, parts[i].c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (next < 0) {
      const int err = errno;
      struct stat st {};
      if (::fstatat(dir.fd, parts[i].c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0 &&
          S_ISLNK(st.st_mode)) {
        return refuse(PathRefusal::kSymlink, where + " is a symbolic link");
      }
      if (err == ENOENT) return refuse(PathRefusal::kMissing, where + " does not exist");
      return refuse(PathRefusal::kSystem, where + ": " + std::strerror(err));
    }
    Fd old(std::exchange(dir.fd, next));
  }

  int flags = O_CLOEXEC | O_NOFOLLOW | O_NOCTTY | O_NONBLOCK;
  switch (mode) {
    case OpenMode::kRead:
      flags |= O_RDONLY;
      break;
    case OpenMode::kCreate:
      flags |= O_WRONLY | O_CREAT | O_EXCL;
      break;
    case OpenMode::kReplace:
      flags |= O_WRONLY | O_CREAT;  // truncated below, once it is known to be a regular file
      break;
  }
  out.path = where + "/" + parts.back();
  Fd file(::openat(dir.fd, parts.back().c_str(), flags, 0640));
  if (file.fd < 0) {
    const int err = errno;
    if (err == ELOOP) return refuse(PathRefusal::kSymlink, out.path + " is a symbolic link");
    if (err == EEXIST) return refuse(PathRefusal::kExists, out.path + " exists");
    if (err == ENOENT) return refuse(PathRefusal::kMissing, out.path + " does not exist");
    return refuse(PathRefusal::kSystem, out.path + ": " + std::strerror(err));
  }
  struct stat st {};
  if (::fstat(file.fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    return refuse(PathRefusal::kNotRegular, out.path + " is not a regular file");
  }
  if (mode == OpenMode::kReplace && ::ftruncate(file.fd, 0) != 0) {
    return refuse(PathRefusal::kSystem, out.path + ": truncate: " + std::strerror(errno));
  }
  ::fcntl(file.fd, F_SETFL, ::fcntl(file.fd, F_GETFL) & ~O_NONBLOCK);
  out.fd = file.release();
  return out;
}

}  // namespace spmscan::api
