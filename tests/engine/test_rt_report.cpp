// test_rt_report.cpp: the start-up probe — SCHED_FIFO granted, not asked for, or refused (with
// the true reason), and a refused memory lock — the engine runs on in every case.
#include <gtest/gtest.h>

#include <cerrno>

#include "engine/rt_thread.hpp"
#include "engine_fixture.hpp"

namespace spmscan::engine_test {
namespace {

using engine::Status;

// A system that refuses SCHED_FIFO the way an unprivileged one does.
int refuse_explicit_sched(pthread_t* t, const pthread_attr_t* a, void* (*fn)(void*), void* arg) {
  int inherit = 0;
  pthread_attr_getinheritsched(a, &inherit);
  if (inherit == PTHREAD_EXPLICIT_SCHED) return EPERM;
  return pthread_create(t, a, fn, arg);
}

int refuse_lock(int) {
  errno = ENOMEM;
  return -1;
}

struct RestoreSyscalls {
  ~RestoreSyscalls() { engine::set_rt_syscalls({}); }
};

TEST(RtReport, FifoGrantedOrTheReasonSaid) {
  Rig rig;
  const engine::RtReport& r = rig.engine->rt_report();
  EXPECT_TRUE(r.sched_fifo || !r.sched_reason.empty());
  if (r.sched_fifo) {
    EXPECT_TRUE(r.sched_reason.empty());
  }
  ASSERT_TRUE(rig.wait([](const Status& s) { return s.heartbeat > 2; }));
  EXPECT_EQ(rig.engine->status().sched_fifo, r.sched_fifo);
}

TEST(RtReport, PriorityZeroDoesNotAsk) {
  engine::EngineSetup setup = quick_setup();
  setup.rt_priority = 0;
  Rig rig(setup);
  const engine::RtReport& r = rig.engine->rt_report();
  EXPECT_FALSE(r.sched_fifo);
  EXPECT_NE(r.sched_reason.find("rt_priority = 0"), std::string::npos) << r.sched_reason;
  EXPECT_TRUE(rig.wait([](const Status& s) { return s.heartbeat > 2; }));
}

TEST(RtReport, RefusedFifoFallsBackAndSaysWhy) {
  RestoreSyscalls restore;
  engine::set_rt_syscalls({&refuse_explicit_sched, nullptr});
  Rig rig;
  const engine::RtReport& r = rig.engine->rt_report();
  EXPECT_FALSE(r.sched_fifo);
  EXPECT_NE(r.sched_reason.find("EPERM"), std::string::npos) << r.sched_reason;
  EXPECT_NE(r.sched_reason.find("CAP_SYS_NICE"), std::string::npos) << r.sched_reason;
  EXPECT_NE(r.sched_reason.find("LimitRTPRIO=10"), std::string::npos) << r.sched_reason;
  EXPECT_NE(r.sched_reason.find("SCHED_OTHER"), std::string::npos) << r.sched_reason;
  // It runs on, SCHED_OTHER.
  EXPECT_TRUE(rig.wait([](const Status& s) { return s.heartbeat > 2; }));
  EXPECT_FALSE(rig.engine->status().sched_fifo);
  EXPECT_TRUE(rig.engine->scan_start().ok());
  EXPECT_TRUE(rig.wait_state(engine::State::kCorrecting));
}

TEST(RtReport, RefusedMemoryLockSaysWhy) {
  RestoreSyscalls restore;
  engine::set_rt_syscalls({&pthread_create, &refuse_lock});
  engine::EngineSetup setup = quick_setup();
  setup.lock_memory = true;
  Rig rig(setup, quick_settings(), 1000);
  const engine::RtReport& r = rig.engine->rt_report();
  EXPECT_FALSE(r.memory_locked);
  EXPECT_NE(r.memory_reason.find("RLIMIT_MEMLOCK"), std::string::npos) << r.memory_reason;
  EXPECT_NE(r.memory_reason.find("CAP_IPC_LOCK"), std::string::npos) << r.memory_reason;
  EXPECT_TRUE(rig.wait([](const Status& s) { return s.heartbeat > 2; }));
}

TEST(RtReport, SetupIsValidatedByField) {
  MockDriver d(10);
  auto info = d.configure(nlohmann::json::object(), 20e3);
  engine::EngineSetup setup = quick_setup();
  setup.period_s = 0.5;
  auto e = engine::Engine::make(setup, d, info.value(), quick_settings());
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().field, "period_s");
}

}  // namespace
}  // namespace spmscan::engine_test
