// rt_thread.hpp: the RT thread's creation — stack, SCHED_FIFO, CPU pinning, memory lock — and
// the true reason whenever the system refuses one of them.
#pragma once

#include <pthread.h>

#include <cstddef>
#include <string>

namespace spmscan::engine {

/// The system calls the start-up probe makes, replaceable so that tests can play a system
/// that refuses them (the process here may well be privileged).
struct RtSyscalls {
  int (*create)(pthread_t*, const pthread_attr_t*, void* (*)(void*), void*) = &pthread_create;
  int (*lock_all)(int flags) = nullptr;  ///< mlockall; nullptr for the real one
};
/// Replaces the probe's system calls (tests only; call before Engine::start()).
void set_rt_syscalls(const RtSyscalls& s);

/// A function the RT thread calls first thing, in its own context (tests count its
/// allocations through it); nullptr for none.
void set_rt_thread_hook(void (*hook)());

/// How to create the RT thread.
struct RtThreadConfig {
  std::size_t stack_bytes = 256 * 1024;  ///< explicit stack size
  int priority = 80;                     ///< SCHED_FIFO priority; 0: do not ask for it
  int cpu = -1;                          ///< CPU to pin to, −1 for none
};

/// What creating the thread found out.
struct RtThreadResult {
  bool started = false;      ///< the thread runs
  bool sched_fifo = false;   ///< with SCHED_FIFO
  std::string sched_reason;  ///< why not (empty when granted)
  std::string error;         ///< why no thread could start at all
};

/// Creates the thread running fn(arg): asks for SCHED_FIFO with PTHREAD_EXPLICIT_SCHED, and
/// when that is refused creates it SCHED_OTHER, saying why (errno text and what to change).
RtThreadResult start_rt_thread(const RtThreadConfig& c, void* (*fn)(void*), void* arg,
                               pthread_t* thread);

/// mlockall(MCL_CURRENT | MCL_FUTURE); false with the reason (RLIMIT_MEMLOCK, CAP_IPC_LOCK)
/// when refused.
bool lock_memory(std::string* reason);
/// munlockall() after a successful lock_memory().
void unlock_memory();

/// In the RT thread, first: names it "spmscan-rt", touches `bytes` of its stack so that no
/// page fault happens later, and runs the hook of set_rt_thread_hook().
void rt_thread_begin(std::size_t bytes);

}  // namespace spmscan::engine
