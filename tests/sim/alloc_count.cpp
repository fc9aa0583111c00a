// alloc_count.cpp: replaces global operator new in test_sim so a test can count allocations.
// A separate translation unit, so that no caller sees malloc/free inlined behind new/delete.
#include <atomic>
#include <cstdlib>
#include <new>

namespace spmscan::test {

std::atomic<long> g_allocations{0};

/// Allocations made by the whole test binary so far.
long allocation_count() {
  return g_allocations.load(std::memory_order_relaxed);
}

}  // namespace spmscan::test

void* operator new(std::size_t n) {
  spmscan::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
