// socket_file.cpp: the Unix socket's file — stale-socket removal, mode and group, identity.
#include "rpc/socket_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

#include <grp.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

namespace spmscan::rpc {

namespace {

constexpr const char* kPathField = "/api/socket_path";

std::string errno_text(int err) {
  return std::strerror(err);
}

std::string octal(unsigned mode) {
  char text[16];
  std::snprintf(text, sizeof text, "0%o", mode);
  return text;
}

/// True when a server accepts connections on the socket at `path` (connect succeeds).
bool someone_listens(const std::string& path) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  const bool connected = ::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0;
  ::close(fd);
  return connected;
}

}  // namespace

Result<bool> prepare_socket_path(const std::string& path) {
  constexpr std::size_t kMax = sizeof(sockaddr_un::sun_path) - 1;
  if (path.empty() || path.size() > kMax) {
    return ParamError{kPathField, "\"" + path + "\"",
                      "a path of 1 … " + std::to_string(kMax) + " bytes", ""};
  }
  const std::size_t slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "."
                          : slash == 0               ? "/"
                                                     : path.substr(0, slash);
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    return ParamError{kPathField, "\"" + path + "\"", "a path in an existing directory",
                      "directory " + dir +
                          " does not exist (the config or systemd's "
                          "RuntimeDirectory= must create it)"};
  }
  if ((st.st_mode & S_IWOTH) != 0 && (st.st_mode & S_ISVTX) == 0) {
    return ParamError{kPathField, "\"" + path + "\"",
                      "a path in a directory others cannot write to (or one with the sticky bit)",
                      "directory " + dir + " has mode " + octal(st.st_mode & 07777) +
                          ": anyone could replace the socket"};
  }
  if (::lstat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return true;
    return ParamError{kPathField, "\"" + path + "\"", "a path the daemon may use",
                      "lstat: " + errno_text(errno)};
  }
  if (!S_ISSOCK(st.st_mode)) {
    return ParamError{kPathField, "\"" + path + "\"", "a free path or a stale socket",
                      "a file that is not a socket is there; not removing it"};
  }
  if (someone_listens(path)) {
    return ParamError{kPathField, "\"" + path + "\"", "a free path or a stale socket",
                      "another server is listening on it"};
  }
  if (::unlink(path.c_str()) != 0) {
    return ParamError{kPathField, "\"" + path + "\"", "a path the daemon may use",
                      "removing the stale socket: " + errno_text(errno)};
  }
  return true;
}

Result<bool> set_socket_access(const std::string& path, unsigned mode, const std::string& group) {
  if (mode > 0777 || (mode & S_IWOTH) != 0) {
    return ParamError{"/api/socket_mode", octal(mode), "0 … 0777 without o+w (e.g. 0660)",
                      "the socket " + path + " would be writable by others: anyone could connect"};
  }
  if (::chmod(path.c_str(), mode) != 0) {
    return ParamError{"/api/socket_mode", octal(mode), "0 … 0777",
                      "chmod " + path + ": " + errno_text(errno)};
  }
  if (group.empty()) return true;
  struct group entry {};
  struct group* found = nullptr;
  std::vector<char> buffer(16384);
  const int err = ::getgrnam_r(group.c_str(), &entry, buffer.data(), buffer.size(), &found);
  if (found == nullptr) {
    return ParamError{"/api/socket_group", "\"" + group + "\"", "the name of an existing group",
                      err != 0 ? "getgrnam: " + errno_text(err) : "no such group"};
  }
  if (::chown(path.c_str(), static_cast<uid_t>(-1), found->gr_gid) != 0) {
    return ParamError{"/api/socket_group", "\"" + group + "\"",
                      "a group the daemon's user belongs to",
                      "chown " + path + ": " + errno_text(errno)};
  }
  return true;
}

FileId file_id(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return {};
  return FileId{st.st_dev, st.st_ino, true};
}

}  // namespace spmscan::rpc
