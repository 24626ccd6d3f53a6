// Allocation counting for the unit tests (tests/support/allocation_counter.hpp), moved from
// tests/unit/qp/test_dual_active_set.cpp so that every test file of the one executable can use it.
// Counts every global operator new and (glibc, not under AddressSanitizer, which owns malloc there)
// every malloc, but only while counting is on. Eigen's dynamic storage uses malloc directly, so the
// malloc hook is what catches Eigen temporaries.
#include "allocation_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<bool> g_count_allocations{false};
std::atomic<long> g_allocations{0};
inline void NoteAllocation() {
  if (g_count_allocations.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
}
}  // namespace

#if defined(__SANITIZE_ADDRESS__)
#define UAVMPC_TEST_MALLOC_HOOK 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define UAVMPC_TEST_MALLOC_HOOK 0
#endif
#endif
#if !defined(UAVMPC_TEST_MALLOC_HOOK)
#if defined(__GLIBC__) && defined(__linux__)
#define UAVMPC_TEST_MALLOC_HOOK 1
#else
#define UAVMPC_TEST_MALLOC_HOOK 0
#endif
#endif

#if UAVMPC_TEST_MALLOC_HOOK
extern "C" void* __libc_malloc(std::size_t size);  // NOLINT(bugprone-reserved-identifier)
extern "C" void* malloc(std::size_t size) {        // NOLINT
  NoteAllocation();
  return __libc_malloc(size);
}
#endif

void* operator new(std::size_t size) {
  NoteAllocation();
  if (size == 0) size = 1;
  if (void* p = std::malloc(size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return ::operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  NoteAllocation();
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return ::operator new(size, std::nothrow); }
// The deletes go through one out-of-line function (keeps GCC's -Wmismatched-new-delete quiet when
// it inlines a delete next to the matching new).
namespace {
[[gnu::noinline]] void ReleaseBlock(void* p) noexcept { std::free(p); }
}  // namespace
void operator delete(void* p) noexcept { ReleaseBlock(p); }
void operator delete[](void* p) noexcept { ReleaseBlock(p); }
void operator delete(void* p, std::size_t) noexcept { ReleaseBlock(p); }
void operator delete[](void* p, std::size_t) noexcept { ReleaseBlock(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { ReleaseBlock(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { ReleaseBlock(p); }

void uavmpc::test::StartCountingAllocations() {
  g_allocations = 0;
  g_count_allocations = true;
}
long uavmpc::test::StopCountingAllocations() {
  g_count_allocations = false;
  return g_allocations.load();
}
