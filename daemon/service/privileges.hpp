// privileges.hpp: the optional drop to run_as_user/run_as_group once real time is acquired.
#pragma once

#include <string>

#include <sys/types.h>

#include "model/result.hpp"

namespace spmscan::service {

/// The user and group to run as, looked up by name.
struct Identity {
  std::string user;
  uid_t uid = 0;
  gid_t gid = 0;
};

/// Looks up `user` (and `group`; empty: the user's primary group). Errors name the config
/// field (/run_as_user, /run_as_group) and the name that does not exist.
Result<Identity> lookup_identity(const std::string& user, const std::string& group);

/// Drops to `who` for good: supplementary groups set to its group alone, then setgid, then
/// setuid, and verifies that root cannot be regained. Call after SCHED_FIFO and mlockall were
/// granted and the sockets are bound: those are kept. With `memory_locked`, RLIMIT_MEMLOCK is
/// lifted first (mlockall's MCL_FUTURE would make later allocations fail past it); when that
/// is not permitted, the memory locked so far stays locked and no more is, said in `note`.
Result<bool> drop_privileges(const Identity& who, bool memory_locked, std::string* note);

}  // namespace spmscan::service
