// trace_compare ACTUAL.csv GOLDEN.csv: exit 0 when equal within the golden tolerances, 1 otherwise
// (printing the first difference: row, time, column and both values), 2 on unreadable input.
//
// The tolerances, in one place: far above the integrator's (rtol 1e-10, atol 1e-12 by default) and
// far below any change of behaviour a reader of the trace would notice.
#include <cstdio>
#include <exception>

#include "io/csv.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: trace_compare ACTUAL.csv GOLDEN.csv\n");
    return 2;
  }
  const std::vector<uavmpc::io::ColumnTolerance> tolerances = {
      {"t", 1e-12, 0.0},  // sample instants
      {"qp_", 0.0, 0.0},  // status, iterations and active-set size: exact
      {"", 1e-7, 1e-6},   // r_, y_, u_, du_, d_: signals
  };
  try {
    const auto actual = uavmpc::io::ReadTraceCsv(argv[1]);
    const auto golden = uavmpc::io::ReadTraceCsv(argv[2]);
    const auto result = uavmpc::io::CompareTraces(actual, golden, tolerances);
    if (!result.equal) {
      std::printf("%s\n", result.message.c_str());
      return 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  return 0;
}
