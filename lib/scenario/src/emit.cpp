// ToYaml: the effective scenario with every default filled in (uavmpc run --print-config).
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>

#include "loader_detail.hpp"
#include "scenario/loader.hpp"
#include "schema_blocks.hpp"
#include "yaml_emit.hpp"

namespace uavmpc::scenario::detail {
/// The argument of the emitter specialisation below: a string yaml-cpp would write plain.
struct VerbatimScalar {
  const std::string* text;
};
}  // namespace uavmpc::scenario::detail

namespace YAML {
// An explicit specialisation of the emitter's public member template WriteIntegralType for a type
// of ours. Its body is Emitter::Write's own branch for a plain scalar of at most 1024 characters
// (PrepareNode, the text, StartedScalar), without the regular-expression test that decides the
// branch (yaml_emit.hpp) and without the std::stringstream the generic template would build (its
// locale look-ups were a tenth of a sweep point). It uses members of yaml-cpp 0.7's emitter.h: a
// version without them fails to compile here rather than write something else.
template <>
Emitter& Emitter::WriteIntegralType<uavmpc::scenario::detail::VerbatimScalar>(
    uavmpc::scenario::detail::VerbatimScalar value) {
  if (!good()) return *this;
  PrepareNode(EmitterNodeType::Scalar);
  m_stream << *value.text;
  StartedScalar();
  return *this;
}
}  // namespace YAML

namespace uavmpc::scenario {
namespace detail {

std::string Num(double v) {
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  return fmt::format("{}", v);
}

bool IsCertainlyPlain(const std::string& text, bool block_context) {
  if (text.empty() || text.size() > 1024 || text == "-" || text == "null" || text == "Null" || text == "NULL")
    return false;
  auto word = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.' ||
           c == '+' || c == '-' || c == '/' || c == '(' || c == ')' || c == ' ';
  };
  if (!word(text[0])) return false;
  for (const char c : text) {
    const bool ok = block_context ? (c >= 0x20 && c <= 0x7e && c != ':' && c != '#') : word(c);
    if (!ok) return false;
  }
  // A blank may not open or close a plain scalar, nor follow an opening '-'.
  return text.front() != ' ' && text.back() != ' ' && !(text[0] == '-' && text[1] == ' ');
}

YAML::Emitter& operator<<(YAML::Emitter& e, const YamlText& s) {
  if (IsCertainlyPlain(s.text, s.block_context)) return e.WriteIntegralType(VerbatimScalar{&s.text});
  return e << s.text;
}

void EmitList(YAML::Emitter& e, const std::vector<double>& v) {
  e << YAML::Flow << YAML::BeginSeq;
  for (double x : v) e << YamlNum(x);
  e << YAML::EndSeq;
}

void EmitHorizon(YAML::Emitter& e, const std::vector<double>& v) {
  if (v.size() == 1)
    e << YamlNum(v[0]);
  else
    EmitList(e, v);
}

void EmitMatrix(YAML::Emitter& e, const Matrix& m) {
  e << YAML::BeginSeq;
  for (Index r = 0; r < m.rows(); ++r) {
    e << YAML::Flow << YAML::BeginSeq;
    for (Index c = 0; c < m.cols(); ++c) e << YamlNum(m(r, c));
    e << YAML::EndSeq;
  }
  e << YAML::EndSeq;
}

void EmitModel(YAML::Emitter& e, const ModelSpec& m) {
  auto& spec = const_cast<ModelSpec&>(m);  // the emitting archive only reads it
  schema::EmitArchive::EmitKeys(e, [&](schema::Archive& a) { schema::Serialize(a, spec, ""); });
}

void EmitSquare(YAML::Emitter& e, const Matrix& m) {
  if (m.isDiagonal(0.0)) {
    e << YAML::Flow << YAML::BeginSeq;
    for (Index i = 0; i < m.rows(); ++i) e << YamlNum(m(i, i));
    e << YAML::EndSeq;
  } else {
    EmitMatrix(e, m);
  }
}

}  // namespace detail

std::string ToYaml(const Scenario& s) {
  YAML::Emitter e;
  auto& spec = const_cast<Scenario&>(s);  // the archives visit mutable fields; emitting only reads them
  schema::EmitArchive::EmitMap(
      e, [&](schema::Archive& a) { schema::SerializeScenario(a, spec); }, false);  // loader.cpp
  return std::string(e.c_str()) + "\n";
}

}  // namespace uavmpc::scenario
