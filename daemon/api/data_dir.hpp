// data_dir.hpp: the one directory clients may name files in — path resolution and safe opening.
#pragma once

#include <cstdint>
#include <string>

#include <sys/types.h>

#include "model/result.hpp"

namespace spmscan::api {

/// The longest client path and path component accepted (Linux's PATH_MAX − 1 and NAME_MAX).
inline constexpr std::size_t kMaxClientPathBytes = 4095;
inline constexpr std::size_t kMaxNameBytes = 255;

/// How a client's file is opened: read an existing file, create a new one (O_CREAT|O_EXCL), or
/// create or replace one (O_CREAT|O_TRUNC).
enum class OpenMode : std::uint8_t { kRead, kCreate, kReplace };

/// Why a client path was refused.
enum class PathRefusal : std::uint8_t {
  kNone,
  kEmpty,       ///< "" or a path naming the directory itself
  kNulByte,     ///< a NUL byte inside
  kTooLong,     ///< longer than kMaxClientPathBytes, or a component longer than kMaxNameBytes
  kEscapes,     ///< a ".." component, or an absolute path outside the data directory
  kSymlink,     ///< a symbolic link among the components (final or parents)
  kNotRegular,  ///< the file is a directory, a FIFO, a device, …
  kExists,      ///< kCreate and the file exists
  kMissing,     ///< the file (kRead) or a parent directory does not exist
  kSystem,      ///< another error of the system (errno text in the message)
};

/// A file opened for a client: its descriptor (owned; close it) and its absolute path, or why
/// not (`refusal` and `error`, whose message names the client's path).
struct DataFile {
  int fd = -1;
  std::string path;
  PathRefusal refusal = PathRefusal::kNone;
  ParamError error{};
  bool ok() const { return refusal == PathRefusal::kNone; }
};

/// The data directory (config key data_dir). Client paths are relative to it or absolute
/// inside it; each component is opened with O_NOFOLLOW from the directory's own descriptor, so
/// no symlink, "..", or absolute path leads outside it, even if the tree changes meanwhile.
class DataDir {
 public:
  explicit DataDir(std::string dir) : dir_(std::move(dir)) {}

  /// Creates the directory (mode 0750, parents as needed) when missing; refuses one that is
  /// not a directory or is writable by others. With an owner (the run_as_user the daemon will
  /// drop to) it is given to that user. Errors name the field /data_dir.
  Result<bool> create(uid_t owner = static_cast<uid_t>(-1),
                      gid_t group = static_cast<gid_t>(-1)) const;

  /// Opens `client_path` for `mode` (O_CLOEXEC, files created 0640). `field` is the JSON path
  /// of the request's parameter, for the error.
  DataFile open(const std::string& client_path, OpenMode mode,
                const std::string& field = "/path") const;

  const std::string& path() const { return dir_; }  ///< as configured

 private:
  std::string dir_;
};

}  // namespace spmscan::api
