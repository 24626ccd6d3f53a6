#pragma once
/// Text in messages: numbers with six significant digits, as iostream prints them ("12.5",
/// "1e+06"), and user text cut to a bounded length (an error never echoes a 1 MB input back).
#include <cstddef>
#include <sstream>
#include <string>

namespace uavmpc {

inline std::string MessageNumber(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

/// text when it has at most max_bytes bytes; else its head and tail around "…(N bytes)…", cut at
/// UTF-8 character boundaries (so valid UTF-8 stays valid).
inline std::string Abbreviate(const std::string& text, std::size_t max_bytes = 120) {
  if (text.size() <= max_bytes) return text;
  auto boundary = [&text](std::size_t i) {  // back to the start of the character containing byte i
    while (i > 0 && i < text.size() && (static_cast<unsigned char>(text[i]) & 0xC0) == 0x80) --i;
    return i;
  };
  const std::size_t head = boundary(max_bytes * 2 / 3), tail = boundary(text.size() - max_bytes / 4);
  return text.substr(0, head) + "…(" + std::to_string(text.size()) + " bytes)…" + text.substr(tail);
}

}  // namespace uavmpc
