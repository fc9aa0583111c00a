// alloc_counter.cpp: global operator new/delete (every form, aligned too) replaced to count calls
// per thread, over all threads, and on watched threads. A translation unit of its own, so that
// no caller sees malloc/free inlined behind new/delete.
#include "alloc_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {

thread_local std::uint64_t t_allocations = 0;
thread_local bool t_watched = false;
std::atomic<std::uint64_t> g_allocations{0};
std::atomic<std::uint64_t> g_watched{0};

void count_new() {
  ++t_allocations;
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (t_watched) g_watched.fetch_add(1, std::memory_order_relaxed);
}

void release(void* p) noexcept {
  if (p && t_watched) g_watched.fetch_add(1, std::memory_order_relaxed);
  std::free(p);
}

void* allocate(std::size_t n) {
  count_new();
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}

void* allocate_aligned(std::size_t n, std::align_val_t a) {
  count_new();
  const std::size_t align = static_cast<std::size_t>(a);
  const std::size_t size = (n + align - 1) / align * align;  // aligned_alloc wants a multiple
  if (void* p = std::aligned_alloc(align, size == 0 ? align : size)) return p;
  throw std::bad_alloc();
}

}  // namespace

namespace spmscan::test {

std::uint64_t thread_allocations() {
  return t_allocations;
}
std::uint64_t total_allocations() {
  return g_allocations.load(std::memory_order_relaxed);
}
void watch_this_thread(bool on) {
  t_watched = on;
}
std::uint64_t watched_calls() {
  return g_watched.load(std::memory_order_relaxed);
}
void reset_watched() {
  g_watched.store(0, std::memory_order_relaxed);
}

}  // namespace spmscan::test

void* operator new(std::size_t n) {
  return allocate(n);
}
void* operator new[](std::size_t n) {
  return allocate(n);
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return allocate(n);
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept {
  return operator new(n, t);
}
void* operator new(std::size_t n, std::align_val_t a) {
  return allocate_aligned(n, a);
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return allocate_aligned(n, a);
}
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  try {
    return allocate_aligned(n, a);
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t& t) noexcept {
  return operator new(n, a, t);
}
void operator delete(void* p) noexcept {
  release(p);
}
void operator delete[](void* p) noexcept {
  release(p);
}
void operator delete(void* p, std::size_t) noexcept {
  release(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  release(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  release(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  release(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  release(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  release(p);
}
