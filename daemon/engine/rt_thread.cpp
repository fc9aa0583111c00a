// rt_thread.cpp: pthread attributes for the RT thread, the SCHED_OTHER fallback and the
// memory lock, each refusal explained.
#include "engine/rt_thread.hpp"

#include <alloca.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <string>

namespace spmscan::engine {
namespace {

RtSyscalls g_syscalls;
std::atomic<void (*)()> g_hook{nullptr};

std::string errno_text(int e) {
  const char* name = e == EPERM    ? "EPERM"
                     : e == EINVAL ? "EINVAL"
                     : e == ENOMEM ? "ENOMEM"
                     : e == EAGAIN ? "EAGAIN"
                                   : "error";
  return std::string(name) + " (" + std::strerror(e) + ")";
}

std::string rlimit_text(int resource) {
  rlimit r{};
  if (getrlimit(resource, &r) != 0) return "unknown";
  return r.rlim_cur == RLIM_INFINITY ? "unlimited" : std::to_string(r.rlim_cur);
}

}  // namespace

void set_rt_syscalls(const RtSyscalls& s) {
  g_syscalls = s;
}

void set_rt_thread_hook(void (*hook)()) {
  g_hook.store(hook);
}

RtThreadResult start_rt_thread(const RtThreadConfig& c, void* (*fn)(void*), void* arg,
                               pthread_t* thread) {
  RtThreadResult r;
  // Attributes every attempt shares: the explicit stack and the CPU.
  auto base = [&c](pthread_attr_t* a) {
    pthread_attr_init(a);
    pthread_attr_setstacksize(a, c.stack_bytes);
    if (c.cpu >= 0) {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(c.cpu, &set);
      pthread_attr_setaffinity_np(a, sizeof set, &set);
    }
  };
  pthread_attr_t attr;
  if (c.priority > 0) {
    base(&attr);
    sched_param sp{};
    sp.sched_priority = c.priority;
    pthread_attr_setinheritsched(&attr, PTHREAD_EXPLICIT_SCHED);
    pthread_attr_setschedpolicy(&attr, SCHED_FIFO);
    int e = pthread_attr_setschedparam(&attr, &sp);
    if (e == 0) e = g_syscalls.create(thread, &attr, fn, arg);
    pthread_attr_destroy(&attr);
    if (e == 0) {
      r.started = r.sched_fifo = true;
      return r;
    }
    const std::string prio = std::to_string(c.priority);
    if (e == EPERM) {
      r.sched_reason = errno_text(e) + ": SCHED_FIFO priority " + prio +
                       " needs CAP_SYS_NICE or RLIMIT_RTPRIO ≥ " + prio + " (now " +
                       rlimit_text(RLIMIT_RTPRIO) + "; LimitRTPRIO=" + prio +
                       " in the unit); running SCHED_OTHER";
    } else if (e == EINVAL) {
      r.sched_reason = errno_text(e) + ": SCHED_FIFO priority " + prio + " is outside 1 … " +
                       std::to_string(sched_get_priority_max(SCHED_FIFO)) +
                       " (engine.rt_priority); running SCHED_OTHER";
    } else {
      r.sched_reason = errno_text(e) + " creating a SCHED_FIFO thread; running SCHED_OTHER";
    }
  } else {
    r.sched_reason = "SCHED_FIFO not requested (engine.rt_priority = 0); running SCHED_OTHER";
  }
  base(&attr);
  pthread_attr_setinheritsched(&attr, PTHREAD_INHERIT_SCHED);
  const int e = g_syscalls.create(thread, &attr, fn, arg);
  pthread_attr_destroy(&attr);
  if (e != 0) {
    r.error = errno_text(e) + " creating the RT thread (stack " + std::to_string(c.stack_bytes) +
              " bytes, cpu " + std::to_string(c.cpu) + ")";
    return r;
  }
  r.started = true;
  return r;
}

bool lock_memory(std::string* reason) {
  const int flags = MCL_CURRENT | MCL_FUTURE;
  const int rc = g_syscalls.lock_all ? g_syscalls.lock_all(flags) : mlockall(flags);
  if (rc == 0) return true;
  const int e = errno;
  if (e == ENOMEM) {
    *reason = errno_text(e) + ": RLIMIT_MEMLOCK is " + rlimit_text(RLIMIT_MEMLOCK) +
              " bytes; raise it (LimitMEMLOCK=infinity in the unit) or grant CAP_IPC_LOCK";
  } else if (e == EPERM) {
    *reason = errno_text(e) +
              ": locking memory needs CAP_IPC_LOCK or a large enough "
              "RLIMIT_MEMLOCK (LimitMEMLOCK=infinity in the unit)";
  } else {
    *reason = errno_text(e) + " from mlockall(MCL_CURRENT | MCL_FUTURE)";
  }
  return false;
}

void unlock_memory() {
  munlockall();
}

void rt_thread_begin(std::size_t bytes) {
  pthread_setname_np(pthread_self(), "spmscan-rt");
  // Touch the stack below this frame, leaving room for the frames the loop itself needs.
  constexpr std::size_t kReserve = 32 * 1024;
  if (bytes > 2 * kReserve) {
    auto* p = static_cast<volatile char*>(alloca(bytes - 2 * kReserve));
    for (std::size_t i = 0; i < bytes - 2 * kReserve; i += 4096)
      p[i] = 0;
  }
  if (auto* hook = g_hook.load()) hook();
}

}  // namespace spmscan::engine
