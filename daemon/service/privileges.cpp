// privileges.cpp: the optional drop to run_as_user/run_as_group once real time is acquired.
#include "service/privileges.hpp"

#include <cerrno>
#include <cstring>
#include <vector>

#include <grp.h>
#include <pwd.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

namespace spmscan::service {

namespace {

std::string quoted(const std::string& s) {
  return "\"" + s + "\"";
}

ParamError drop_error(const Identity& who, const std::string& what, int err) {
  return ParamError{"/run_as_user", quoted(who.user), "a user the daemon may switch to",
                    what + ": " + std::strerror(err)};
}

}  // namespace

Result<Identity> lookup_identity(const std::string& user, const std::string& group_name) {
  std::vector<char> buffer(1 << 16);
  struct passwd pw {};
  struct passwd* found = nullptr;
  const int err = ::getpwnam_r(user.c_str(), &pw, buffer.data(), buffer.size(), &found);
  if (found == nullptr) {
    return ParamError{
        "/run_as_user", quoted(user), "the name of an existing user",
        err != 0 ? "getpwnam: " + std::string(std::strerror(err)) : "no such user " + quoted(user)};
  }
  Identity who{user, pw.pw_uid, pw.pw_gid};
  if (group_name.empty()) return who;
  struct group gr {};
  struct group* g = nullptr;
  const int gerr = ::getgrnam_r(group_name.c_str(), &gr, buffer.data(), buffer.size(), &g);
  if (g == nullptr) {
    return ParamError{"/run_as_group", quoted(group_name), "the name of an existing group",
                      gerr != 0 ? "getgrnam: " + std::string(std::strerror(gerr))
                                : "no such group " + quoted(group_name)};
  }
  who.gid = gr.gr_gid;
  return who;
}

Result<bool> drop_privileges(const Identity& who, bool memory_locked, std::string* note) {
  if (memory_locked && who.uid != 0) {
    // mlockall's MCL_FUTURE goes on locking what the process allocates; without CAP_IPC_LOCK
    // that fails once past RLIMIT_MEMLOCK (std::bad_alloc). Lift the limit, or else keep what is
    // locked now (the RT thread allocates nothing later) and lock no more.
    const rlimit unlimited{RLIM_INFINITY, RLIM_INFINITY};
    if (::setrlimit(RLIMIT_MEMLOCK, &unlimited) != 0) {
      const int err = errno;
      if (::mlockall(MCL_CURRENT) != 0) return drop_error(who, "mlockall(MCL_CURRENT)", errno);
      if (note != nullptr) {
        *note = std::string("RLIMIT_MEMLOCK cannot be lifted (") + std::strerror(err) +
                "): the memory locked so far stays locked, later allocations are not locked";
      }
    }
  }
  if (::setgroups(1, &who.gid) != 0) return drop_error(who, "setgroups", errno);
  if (::setgid(who.gid) != 0) return drop_error(who, "setgid", errno);
  if (::setuid(who.uid) != 0) return drop_error(who, "setuid", errno);
  // For good: neither the ids nor root may come back.
  if (::getuid() != who.uid || ::geteuid() != who.uid || ::getgid() != who.gid ||
      ::getegid() != who.gid) {
    return drop_error(who, "ids after setuid", EPERM);
  }
  if (who.uid != 0 && (::setuid(0) == 0 || ::seteuid(0) == 0)) {
    return drop_error(who, "root could be regained", EPERM);
  }
  return true;
}

}  // namespace spmscan::service
