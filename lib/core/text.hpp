#pragma once
/// Numbers in messages: six significant digits, as iostream prints them ("12.5", "1e+06").
#include <sstream>
#include <string>

namespace uavmpc {

inline std::string MessageNumber(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

}  // namespace uavmpc
