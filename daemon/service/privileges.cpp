// privileges.cpp: the optional drop to run_as_user/run_as_group once real time is acquired.
#include "service/privileges.hpp"

#include <cerrno>
#include <cstring>
#include <vector>

#include <grp.h>
#include <pwd.h>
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

Result<bool> drop_privileges(const Identity& who) {
  if (::geteuid() == 0) {
    // The locked memory stays locked, and MCL_FUTURE goes on locking new allocations: without
    // CAP_IPC_LOCK they would fail once past the limit.
    const rlimit unlimited{RLIM_INFINITY, RLIM_INFINITY};
    ::setrlimit(RLIMIT_MEMLOCK, &unlimited);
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
