#pragma once
/// Numerical constants shared across uavmpc, defined once.
#include <limits>

namespace uavmpc {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDeg = kPi / 180.0;  ///< one degree in radians

}  // namespace uavmpc
