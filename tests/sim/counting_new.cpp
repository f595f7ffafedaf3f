// Replaces the test binary's global operator new with one that counts calls. In its own file so
// that no caller sees (and inlines) the malloc/free pair behind new/delete.
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

#include "counting_new.hpp"

namespace {
std::atomic<std::size_t> g_allocations{0};
}  // namespace

std::size_t insd::sim::testing::allocation_count() { return g_allocations.load(); }

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
