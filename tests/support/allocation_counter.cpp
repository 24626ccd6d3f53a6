// The replacement allocation functions behind allocation_counter.hpp. Linked into the unit test
// executable (tests/CMakeLists.txt); the definitions below replace the C++ library's global
// operator new/delete and, without AddressSanitizer, glibc's malloc, calloc and realloc.
#include "allocation_counter.hpp"

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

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

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
std::atomic<long> g_bytes{0};
inline void NoteAllocation(std::size_t bytes) {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    g_bytes.fetch_add(static_cast<long>(bytes), std::memory_order_relaxed);
  }
}
}  // namespace

namespace uavmpc::testing {

bool CountsMalloc() { return UAVMPC_TEST_MALLOC_HOOK != 0; }

AllocationCounter::AllocationCounter() {
  g_allocations.store(0);
  g_bytes.store(0);
  g_counting.store(true);
}
AllocationCounter::~AllocationCounter() {
  if (running_) Stop();
}
long AllocationCounter::count() const { return g_allocations.load(); }
long AllocationCounter::bytes() const { return g_bytes.load(); }
long AllocationCounter::Stop() {
  g_counting.store(false);
  running_ = false;
  return g_allocations.load();
}

}  // namespace uavmpc::testing

#if UAVMPC_TEST_MALLOC_HOOK
// glibc's own entry points (exported by libc.so.6); free() of their blocks is glibc's free.
extern "C" void* __libc_malloc(std::size_t size);                     // NOLINT(bugprone-reserved-identifier)
extern "C" void* __libc_calloc(std::size_t count, std::size_t size);  // NOLINT(bugprone-reserved-identifier)
extern "C" void* __libc_realloc(void* p, std::size_t size);           // NOLINT(bugprone-reserved-identifier)
extern "C" void* malloc(std::size_t size) {                           // NOLINT
  NoteAllocation(size);
  return __libc_malloc(size);
}
extern "C" void* calloc(std::size_t count, std::size_t size) {  // NOLINT
  NoteAllocation(count * size);
  return __libc_calloc(count, size);
}
extern "C" void* realloc(void* p, std::size_t size) {  // NOLINT
  NoteAllocation(size);
  return __libc_realloc(p, size);
}
#endif

// operator new takes its memory from malloc: with the malloc hook that counts it (once); without
// it (AddressSanitizer) operator new counts itself. Aligned new goes through aligned_alloc, which
// is not hooked, so it counts itself always.
namespace {
void* Allocate(std::size_t size) {
  if (size == 0) size = 1;
#if !UAVMPC_TEST_MALLOC_HOOK
  NoteAllocation(size);
#endif
  return std::malloc(size);
}
void* AllocateAligned(std::size_t size, std::size_t alignment) {
  NoteAllocation(size);
  if (size == 0) size = 1;
  size = (size + alignment - 1) / alignment * alignment;  // aligned_alloc: a multiple of the alignment
  return std::aligned_alloc(alignment, size);
}
// The deletes go through one out-of-line function (keeps GCC's -Wmismatched-new-delete quiet when
// it inlines a delete next to the matching new).
[[gnu::noinline]] void Release(void* p) noexcept { std::free(p); }
}  // namespace

void* operator new(std::size_t size) {
  if (void* p = Allocate(size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return ::operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return Allocate(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return Allocate(size); }
void* operator new(std::size_t size, std::align_val_t al) {
  if (void* p = AllocateAligned(size, static_cast<std::size_t>(al))) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t al) { return ::operator new(size, al); }
void* operator new(std::size_t size, std::align_val_t al, const std::nothrow_t&) noexcept {
  return AllocateAligned(size, static_cast<std::size_t>(al));
}
void* operator new[](std::size_t size, std::align_val_t al, const std::nothrow_t&) noexcept {
  return AllocateAligned(size, static_cast<std::size_t>(al));
}
void operator delete(void* p) noexcept { Release(p); }
void operator delete[](void* p) noexcept { Release(p); }
void operator delete(void* p, std::size_t) noexcept { Release(p); }
void operator delete[](void* p, std::size_t) noexcept { Release(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { Release(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { Release(p); }
void operator delete(void* p, std::align_val_t) noexcept { Release(p); }
void operator delete[](void* p, std::align_val_t) noexcept { Release(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { Release(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { Release(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { Release(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { Release(p); }
