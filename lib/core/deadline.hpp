#pragma once
/// The process's time limit (`--timeout` of run, sweep and tune; docs/reliability.md). Long loops
/// call CheckDeadline() — the simulator at every sample, a sweep at every point, the Laguerre
/// quadrature at every interval — which throws TimeLimitExceeded once the limit has passed. The
/// command then ends with its own exit code and, since outputs are committed only at the end,
/// nothing under a final name. Thread-safe; one steady_clock read per check (~20 ns).
#include <atomic>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "core/text.hpp"

namespace uavmpc {

class TimeLimitExceeded : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {
inline std::atomic<std::int64_t> deadline_ns{0};  ///< steady_clock nanoseconds; 0: no limit
inline std::atomic<double> limit_s{0.0};
inline std::int64_t SteadyNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace detail

/// A limit of `seconds` from now (> 0 and finite); 0 or +inf clears it.
inline void SetDeadline(double seconds) {
  if (!(seconds > 0.0) || seconds > 1e9) {
    detail::deadline_ns = 0;
    return;
  }
  detail::limit_s = seconds;
  detail::deadline_ns = detail::SteadyNowNs() + static_cast<std::int64_t>(seconds * 1e9);
}

inline void CheckDeadline() {
  const std::int64_t d = detail::deadline_ns.load(std::memory_order_relaxed);
  if (d != 0 && detail::SteadyNowNs() > d)
    throw TimeLimitExceeded("the time limit of " + MessageNumber(detail::limit_s.load()) +
                            " s (--timeout) was reached");
}

}  // namespace uavmpc
