// socket_file.hpp: the Unix socket's file — stale-socket removal, mode and group, identity.
#pragma once

#include <string>

#include <sys/types.h>

#include "model/result.hpp"

namespace spmscan::rpc {

/// Makes `path` ready for bind(): its directory must exist (the config or systemd's
/// RuntimeDirectory= provides it); an existing socket nobody listens on is removed (stale);
/// anything else there — a live server's socket, a regular file — is an error naming the path.
/// A directory others may write to (o+w without the sticky bit) is refused, naming its mode.
Result<bool> prepare_socket_path(const std::string& path);

/// Sets the bound socket's file mode and, when `group` is not empty, its group (by name).
/// A mode with o+w is refused. Errors name the config field (/api/socket_mode, /api/socket_group).
Result<bool> set_socket_access(const std::string& path, unsigned mode, const std::string& group);

/// Which file a path is, to remove only our own socket at close.
struct FileId {
  dev_t dev = 0;
  ino_t ino = 0;
  bool valid = false;  ///< false: no such file
};
FileId file_id(const std::string& path);  ///< lstat() identity of `path`

}  // namespace spmscan::rpc
