#pragma once
// Heap-allocation counting for the unit tests (tests/unit/allocation_counter.cpp replaces the
// global operator new and, on glibc without AddressSanitizer, malloc, so that Eigen's dynamic
// storage is counted too). Counting is off except inside an AllocationCounter scope.
namespace uavmpc::test {

void StartCountingAllocations();
/// Stops counting and returns the number of allocations since the last start.
long StopCountingAllocations();

/// RAII scope in which allocations are counted.
class AllocationCounter {
 public:
  AllocationCounter() { StartCountingAllocations(); }
  ~AllocationCounter() { StopCountingAllocations(); }
  long Stop() { return StopCountingAllocations(); }
};

}  // namespace uavmpc::test
