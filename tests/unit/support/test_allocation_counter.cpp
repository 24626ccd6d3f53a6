// The allocation counter of tests/support (allocation_counter.hpp) sees what the zero-allocation
// tests rely on it to see: operator new (std::vector) and malloc (Eigen's dynamic storage).
#include <catch2/catch.hpp>
#include <memory>
#include <vector>

#include "allocation_counter.hpp"
#include "core/types.hpp"

using uavmpc::testing::AllocationCounter;
using uavmpc::testing::CountsMalloc;

TEST_CASE("support: the allocation counter counts a std::vector and an Eigen::VectorXd", "[alloc]") {
  {
    AllocationCounter counter;
    auto v = std::make_unique<std::vector<double>>(10);  // two operator new: the vector and its buffer
    const long c = counter.Stop();
    CHECK(c == 2);
    CHECK(v->size() == 10);
  }
  {
    AllocationCounter counter;
    uavmpc::Vector x = uavmpc::Vector::Zero(50);  // Eigen: one std::malloc
    const long c = counter.Stop();
    CHECK(c == (CountsMalloc() ? 1 : 0));  // under AddressSanitizer malloc is not counted
    CHECK(x.size() == 50);
  }
  {
    uavmpc::Vector x = uavmpc::Vector::Zero(50), y = uavmpc::Vector::Ones(50);
    AllocationCounter counter;
    x += 2.0 * y;  // no temporary
    x.swap(y);
    CHECK(counter.Stop() == 0);
  }
  {
    AllocationCounter counter;
    CHECK(counter.count() == 0);  // the count starts at 0, whatever earlier scopes counted
  }
}
