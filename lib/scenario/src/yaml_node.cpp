#include "yaml_node.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "core/text.hpp"
#include "scenario/limits.hpp"
#include "scenario/loader.hpp"

namespace uavmpc::scenario::detail {
namespace {
/// A map key for yaml-cpp's lookup that is not streamable: with a std::string key, yaml-cpp formats
/// every key it does not find into a std::stringstream (the text its invalid node would carry into
/// an error message we never use), and most keys of a scenario are missing, their defaults taken:
/// 2 % of a sweep point. The search itself is yaml-cpp's (a scalar key equal to the text).
struct MapKey {
  std::string text;
  bool operator==(const MapKey& other) const { return text == other.text; }
};
}  // namespace
}  // namespace uavmpc::scenario::detail

template <>
struct YAML::convert<uavmpc::scenario::detail::MapKey> {
  static bool decode(const Node& node, uavmpc::scenario::detail::MapKey& key) {
    if (!node.IsScalar()) return false;
    key.text = node.Scalar();
    return true;
  }
};

namespace uavmpc::scenario::detail {
namespace {
std::string Join(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}
}  // namespace

Node Node::operator[](const std::string& key) const {
  RequireMap();
  if (!node_.IsDefined() || node_.IsNull())
    return Node(YAML::Node(YAML::NodeType::Undefined), Join(path_, key), context_,
                node_.IsDefined() ? node_.Mark() : parent_mark_);
  return Node(node_[MapKey{key}], Join(path_, key), context_, node_.Mark());
}

Node Node::at(std::size_t index) const {
  return Node(node_[index], path_ + "[" + std::to_string(index) + "]", context_, node_.Mark());
}

std::vector<std::string> Node::keys() const {
  std::vector<std::string> k;
  if (!is_map()) return k;
  for (const auto& kv : node_) k.push_back(kv.first.as<std::string>());
  return k;
}

std::string Node::Location() const {
  // An overridden key (or anything below it) is located at its --set argument.
  for (const auto& [p, arg] : context_->overrides) {
    if (path_ == p || path_.rfind(p + ".", 0) == 0 || path_.rfind(p + "[", 0) == 0) return "--set " + arg;
  }
  const bool from_file = node_.IsDefined() && node_.Mark().line >= 0;
  if (!from_file)  // a node an override created (e.g. an unknown constraint signal): located at it
    for (const auto& [p, arg] : context_->overrides)
      if (p.rfind(path_ + ".", 0) == 0 || p.rfind(path_ + "[", 0) == 0) return "--set " + arg;
  YAML::Mark mark = from_file ? node_.Mark() : parent_mark_;
  if (mark.line < 0) return context_->file;
  return context_->file + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

std::string Node::Got() const {
  if (!node_.IsDefined()) return "nothing";
  if (node_.IsNull()) return "null";
  if (node_.IsScalar()) return "'" + Abbreviate(node_.Scalar()) + "'";
  if (node_.IsSequence()) return "a list of " + std::to_string(node_.size());
  if (node_.IsMap()) return "a map";
  return "?";
}

void Node::Fail(const std::string& message) const { throw ScenarioError(Location(), path_, message); }

void Node::RequireMap() const {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) FailGot("must be a map of keys");
}

void Node::RequireSequence() const {
  if (!is_sequence()) FailGot("must be a list");
}

void Node::CheckKeys(std::initializer_list<const char*> allowed) const {
  CheckKeys(std::vector<std::string>(allowed.begin(), allowed.end()));
}

void Node::CheckKeys(const std::vector<std::string>& allowed) const {
  RequireMap();
  if (!is_map()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    bool ok = false;
    for (const auto& a : allowed) ok = ok || key == a;
    if (ok) continue;
    std::string best;
    int best_d = 1 << 30;
    for (const auto& a : allowed) {
      const int d = EditDistance(key, a);
      if (d < best_d) best_d = d, best = a;
    }
    Node child(kv.second, Join(path_, key), context_, node_.Mark());
    // Locate the key itself, not its value.
    Node key_node(kv.first, Join(path_, key), context_, node_.Mark());
    std::string msg = "unknown key";
    if (!best.empty() && best_d <= std::max<int>(2, static_cast<int>(key.size()) / 3))
      msg += "; did you mean '" + best + "'?";
    else {
      msg += "; expected one of:";
      for (const auto& a : allowed) msg += " " + a;
    }
    key_node.Fail(msg);
  }
}

double Node::AsDouble() const {
  if (!node_.IsDefined() || !node_.IsScalar()) FailGot("must be a number");
  const std::string s = node_.Scalar();
  if (s == ".inf" || s == ".Inf" || s == ".INF" || s == "+.inf" || s == "inf" || s == "+inf") {
    return std::numeric_limits<double>::infinity();
  }
  if (s == "-.inf" || s == "-.Inf" || s == "-.INF" || s == "-inf") return -std::numeric_limits<double>::infinity();
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || std::isnan(v) || (errno == ERANGE && v != 0.0) || std::isinf(v))
    FailGot(errno == ERANGE && v != 0.0 ? "is out of the range of a double" : "must be a number");
  // Larger finite numbers overflow the design's products (1e308 became NaN in the QP): use .inf
  // where a key allows it ("no limit").
  if (std::abs(v) > limits::kMaxMagnitude)
    FailGot(fmt::format("must not exceed {:g} in magnitude (docs/reliability.md, Limits)", limits::kMaxMagnitude));
  return v;  // an underflow (1e-400) reads as the nearest double (0 or subnormal)
}

double Node::AsFinite() const {
  const double v = AsDouble();
  if (!std::isfinite(v)) FailGot("must be finite");
  return v;
}

int Node::AsInt() const {
  const double v = AsDouble();
  if (!std::isfinite(v) || v != std::floor(v) || std::abs(v) > 1e9) FailGot("must be a whole number");
  return static_cast<int>(v);
}

bool Node::AsBool() const {
  if (!node_.IsDefined() || !node_.IsScalar()) FailGot("must be true or false");
  const std::string s = node_.Scalar();
  if (s == "true" || s == "True" || s == "yes") return true;
  if (s == "false" || s == "False" || s == "no") return false;
  FailGot("must be true or false");
}

std::string Node::AsString() const {
  if (!node_.IsDefined() || !node_.IsScalar()) FailGot("must be a string");
  return node_.Scalar();
}

std::vector<double> Node::AsDoubleList() const {
  if (is_scalar()) return {AsDouble()};
  RequireSequence();
  std::vector<double> v;
  for (std::size_t i = 0; i < node_.size(); ++i) v.push_back(at(i).AsDouble());
  return v;
}

std::vector<int> Node::AsIntList() const {
  if (is_scalar()) return {AsInt()};
  RequireSequence();
  std::vector<int> v;
  for (std::size_t i = 0; i < node_.size(); ++i) v.push_back(at(i).AsInt());
  return v;
}

Matrix Node::AsMatrix() const {
  if (is_scalar()) return Matrix::Constant(1, 1, AsFinite());
  RequireSequence();
  const std::size_t rows = node_.size();
  if (rows == 0) return Matrix(0, 0);
  std::size_t cols = 0;
  Matrix m;
  for (std::size_t r = 0; r < rows; ++r) {
    const Node row = at(r);
    if (!row.is_sequence()) row.FailGot("must be a row (a list of numbers); write a matrix as a list of rows");
    if (r == 0) {
      cols = row.size();
      m.resize(static_cast<Index>(rows), static_cast<Index>(cols));
    } else if (row.size() != cols) {
      row.Fail("all rows must have " + std::to_string(cols) + " entries (got " + std::to_string(row.size()) + ")");
    }
    for (std::size_t c = 0; c < cols; ++c) m(static_cast<Index>(r), static_cast<Index>(c)) = row.at(c).AsFinite();
  }
  return m;
}

double Node::Double(const std::string& key, double fallback) const {
  const Node n = (*this)[key];
  return n.defined() ? n.AsDouble() : fallback;
}
int Node::Int(const std::string& key, int fallback) const {
  const Node n = (*this)[key];
  return n.defined() ? n.AsInt() : fallback;
}
bool Node::Bool(const std::string& key, bool fallback) const {
  const Node n = (*this)[key];
  return n.defined() ? n.AsBool() : fallback;
}
std::string Node::String(const std::string& key, const std::string& fallback) const {
  const Node n = (*this)[key];
  return n.defined() ? n.AsString() : fallback;
}
Node Node::Required(const std::string& key) const {
  const Node n = (*this)[key];
  if (!n.defined()) n.Fail("is required but missing");
  return n;
}

}  // namespace uavmpc::scenario::detail
