#include "batch/grid.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <set>
#include <sstream>

namespace uavmpc::batch {

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::optional<double> ParseNumber(const std::string& text) {
  const std::string t = Trim(text);
  if (t.empty()) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size() || errno == ERANGE || !std::isfinite(v)) return std::nullopt;
  // strtod also reads hex floats and "infinity"; a range takes plain decimal numbers only.
  for (char c : t)
    if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E'))
      return std::nullopt;
  return v;
}

namespace {

/// A plain decimal literal [+-]digits[.digits] as mantissa · 10^-decimals.
struct Decimal {
  std::int64_t mantissa = 0;
  int decimals = 0;
};

std::optional<Decimal> ParseDecimal(const std::string& text) {
  const std::string t = Trim(text);
  std::size_t i = 0;
  bool negative = false;
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) negative = t[i++] == '-';
  Decimal d;
  bool any_digit = false, dot = false;
  for (; i < t.size(); ++i) {
    const char c = t[i];
    if (c == '.' && !dot) {
      dot = true;
    } else if (std::isdigit(static_cast<unsigned char>(c))) {
      any_digit = true;
      if (d.mantissa > (INT64_C(1) << 52)) return std::nullopt;  // too many digits for exact arithmetic
      d.mantissa = d.mantissa * 10 + (c - '0');
      if (dot) ++d.decimals;
    } else {
      return std::nullopt;  // exponent notation: the floating-point path
    }
  }
  if (!any_digit || d.decimals > 15) return std::nullopt;
  if (negative) d.mantissa = -d.mantissa;
  return d;
}

std::string FormatDecimal(std::int64_t v, int decimals) {
  const bool negative = v < 0;
  std::uint64_t a = negative ? static_cast<std::uint64_t>(-(v + 1)) + 1 : static_cast<std::uint64_t>(v);
  std::string digits = std::to_string(a);
  if (decimals > 0) {
    if (static_cast<int>(digits.size()) <= decimals) digits.insert(0, decimals - digits.size() + 1, '0');
    digits.insert(digits.size() - decimals, ".");
    while (digits.back() == '0') digits.pop_back();
    if (digits.back() == '.') digits.pop_back();
  }
  return (negative && digits != "0" ? "-" : "") + digits;
}

}  // namespace

std::vector<std::string> SplitGridValues(const std::string& values) {
  // Top-level scan: brackets and quotes protect separators.
  auto scan = [&](auto&& at_top_level) {
    int depth = 0;
    char quote = 0;
    for (std::size_t i = 0; i < values.size(); ++i) {
      const char c = values[i];
      if (quote) {
        if (c == quote) quote = 0;
        continue;
      }
      if (c == '\'' || c == '"')
        quote = c;
      else if (c == '[' || c == '{')
        ++depth;
      else if (c == ']' || c == '}') {
        if (--depth < 0) throw GridError(fmt::format("unbalanced '{}' in '{}'", c, values));
      } else if (depth == 0)
        at_top_level(i, c);
    }
    if (quote) throw GridError(fmt::format("unterminated quote in '{}'", values));
    if (depth != 0) throw GridError(fmt::format("unbalanced brackets in '{}'", values));
  };
  bool has_semicolon = false;
  scan([&](std::size_t, char c) { has_semicolon |= c == ';'; });
  const char sep = has_semicolon ? ';' : ',';
  std::vector<std::string> out;
  std::size_t start = 0;
  auto push = [&](std::size_t end) {
    const std::string e = Trim(values.substr(start, end - start));
    if (e.empty()) throw GridError(fmt::format("empty value in '{}'", values));
    out.push_back(e);
    start = end + 1;
  };
  scan([&](std::size_t i, char c) {
    if (c == sep) push(i);
  });
  push(values.size());
  return out;
}

bool ExpandRange(const std::string& text, std::vector<std::string>& out) {
  std::vector<std::string> parts;
  std::stringstream ss(text);
  for (std::string p; std::getline(ss, p, ':');) parts.push_back(p);
  if (parts.size() != 3 || text.back() == ':') return false;
  const auto a = ParseNumber(parts[0]), d = ParseNumber(parts[1]), b = ParseNumber(parts[2]);
  if (!a || !d || !b) return false;
  if (*d == 0.0) throw GridError(fmt::format("range '{}': the step is 0", text));
  if ((*b - *a) * *d < 0.0)
    throw GridError(fmt::format("range '{}': the step points away from the stop value (no values)", text));
  const auto da = ParseDecimal(parts[0]), dd = ParseDecimal(parts[1]), db = ParseDecimal(parts[2]);
  if (da && dd && db) {
    // Exact: scale all three to the same number of decimals.
    const int decimals = std::max({da->decimals, dd->decimals, db->decimals});
    auto scale = [&](const Decimal& x) -> std::optional<std::int64_t> {
      std::int64_t v = x.mantissa;
      for (int i = x.decimals; i < decimals; ++i) {
        if (std::llabs(v) > (INT64_C(1) << 58) / 10) return std::nullopt;
        v *= 10;
      }
      return v;
    };
    const auto A = scale(*da), S = scale(*dd), B = scale(*db);
    if (A && S && B) {
      const std::int64_t n = (*B - *A) / *S + 1;  // same signs: truncation is floor
      if (n < 1 || static_cast<std::uint64_t>(n) > kMaxAxisValues)
        throw GridError(fmt::format("range '{}' has {} values (at most {})", text, n, kMaxAxisValues));
      for (std::int64_t k = 0; k < n; ++k) out.push_back(FormatDecimal(*A + k * *S, decimals));
      return true;
    }
  }
  const double span = (*b - *a) / *d;
  if (span + 1 > static_cast<double>(kMaxAxisValues))
    throw GridError(fmt::format("range '{}' has {:.0f} values (at most {})", text, span + 1, kMaxAxisValues));
  const auto n = static_cast<std::size_t>(std::floor(span + 1e-10)) + 1;
  for (std::size_t k = 0; k < n; ++k) {
    double v = *a + static_cast<double>(k) * *d;
    if (k + 1 == n && std::abs(v - *b) <= 1e-10 * std::abs(*d)) v = *b;
    out.push_back(fmt::format("{}", v));
  }
  return true;
}

GridAxis ParseGridSpec(const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos)
    throw GridError(fmt::format("--grid '{}': a grid reads key.path=v1,v2,... or key.path=start:step:stop", spec));
  GridAxis axis;
  axis.key = Trim(spec.substr(0, eq));
  if (axis.key.empty()) throw GridError(fmt::format("--grid '{}': the key is empty", spec));
  for (char c : axis.key)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '[' || c == ']'))
      throw GridError(fmt::format("--grid '{}': the key '{}' has the character '{}'", spec, axis.key, c));
  const std::string values = Trim(spec.substr(eq + 1));
  if (values.empty()) throw GridError(fmt::format("--grid '{}': no values", spec));
  try {
    for (const auto& element : SplitGridValues(values))
      if (!ExpandRange(element, axis.values)) axis.values.push_back(element);
  } catch (const GridError& e) {
    throw GridError(fmt::format("--grid '{}': {}", spec, e.what()));
  }
  if (axis.values.size() > kMaxAxisValues)
    throw GridError(fmt::format("--grid '{}': {} values (at most {})", spec, axis.values.size(), kMaxAxisValues));
  return axis;
}

std::vector<GridAxis> ParseSweepFile(const std::string& text, const std::string& source) {
  std::vector<GridAxis> axes;
  std::stringstream ss(text);
  int line_no = 0;
  for (std::string line; std::getline(ss, line);) {
    ++line_no;
    const std::string t = Trim(line);
    if (t.empty() || t[0] == '#') continue;
    try {
      axes.push_back(ParseGridSpec(t));
    } catch (const GridError& e) {
      throw GridError(fmt::format("{}:{}: {}", source, line_no, e.what()));
    }
  }
  if (axes.empty()) throw GridError(source + ": the sweep file has no grid lines");
  return axes;
}

Grid::Grid(std::vector<GridAxis> axes) : axes_(std::move(axes)) {
  std::set<std::string> keys;
  for (const auto& a : axes_) {
    if (a.values.empty()) throw GridError(fmt::format("--grid {}: no values", a.key));
    if (!keys.insert(a.key).second) throw GridError(fmt::format("--grid {}: the key is swept twice", a.key));
    if (num_points_ > kMaxPoints / a.values.size())
      throw GridError(fmt::format("the grid has more than {} points", kMaxPoints));
    num_points_ *= a.values.size();
  }
}

std::vector<std::size_t> Grid::Digits(std::size_t index) const {
  std::vector<std::size_t> d(axes_.size());
  for (std::size_t a = axes_.size(); a-- > 0;) {
    d[a] = index % axes_[a].values.size();
    index /= axes_[a].values.size();
  }
  return d;
}

std::vector<std::string> Grid::Values(std::size_t index) const {
  const auto d = Digits(index);
  std::vector<std::string> v(axes_.size());
  for (std::size_t a = 0; a < axes_.size(); ++a) v[a] = axes_[a].values[d[a]];
  return v;
}

std::vector<std::string> Grid::Overrides(std::size_t index) const {
  const auto d = Digits(index);
  std::vector<std::string> v(axes_.size());
  for (std::size_t a = 0; a < axes_.size(); ++a) v[a] = axes_[a].key + "=" + axes_[a].values[d[a]];
  return v;
}

}  // namespace uavmpc::batch
