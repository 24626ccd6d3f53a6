#pragma once
/// Counting heap allocations in tests (tests/support/allocation_counter.cpp, linked into the unit
/// test executable only: it replaces the global allocation functions of the whole program).
///
/// Counted, while an AllocationCounter is alive, on every thread:
///  * every global operator new / new[] (plain, nothrow and aligned forms): std::vector, std::string,
///    std::make_unique, …;
///  * every malloc, calloc and realloc (glibc: the executable's definitions forward to
///    __libc_malloc / __libc_calloc / __libc_realloc, so free() stays glibc's): Eigen's dynamic
///    storage (Eigen::internal::aligned_malloc → std::malloc), C libraries.
/// Under AddressSanitizer (__SANITIZE_ADDRESS__ / __has_feature(address_sanitizer)) ASan owns
/// malloc and its interceptors must not be replaced, so only operator new is counted there
/// (CountsMalloc() is false): an Eigen temporary goes unnoticed under ASan, and the release build's
/// run of the same tests is the one that proves "no allocation". Not counted anywhere:
/// posix_memalign, aligned_alloc and memalign called directly (not used by the code under test).
namespace uavmpc::testing {

/// True when malloc, calloc and realloc are counted (glibc, no AddressSanitizer).
bool CountsMalloc();

/// RAII scope: counts from 0 at construction until Stop() or destruction. Scopes do not nest.
class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  /// Allocations counted so far.
  long count() const;
  /// The bytes they asked for (a realloc counts its new size): the total, not the peak.
  long bytes() const;
  /// Stops counting; returns the count.
  long Stop();

 private:
  bool running_ = true;
};

}  // namespace uavmpc::testing
