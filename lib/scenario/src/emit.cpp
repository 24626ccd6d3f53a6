// ToYaml: the effective scenario with every default filled in (uavmpc run --print-config).
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>

#include "controllers/context.hpp"
#include "flight_mission_schema.hpp"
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
  schema::EmitArchive::EmitKeys(e, [&](schema::Archive& a) { schema::Serialize(a, spec, "", false); });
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

namespace {
using namespace detail;

}  // namespace

void detail::EmitSignalSpec(YAML::Emitter& e, const signals::Signal& s) { schema::EmitSignal(e, s); }

std::string ToYaml(const Scenario& s) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << YamlText{"name"} << YAML::Value << YamlText{s.name, true};
  e << YAML::Key << YamlText{"description"} << YAML::Value << YamlText{s.description, true};
  schema::EmitArchive::EmitKeys(e, [&](schema::Archive& a) {  // schema_model.cpp
    a.Visit(schema::Map("plant", [&](schema::Archive& b) { schema::Serialize(b, const_cast<PlantSpec&>(s.plant)); }));
  });

  e << YAML::Key << YamlText{"disturbances"} << YAML::Value;
  // The schema's block (schema_blocks.cpp); emitting leaves the specs as they are.
  schema::DisturbancesKey(const_cast<Scenario&>(s), nullptr).emit(e);

  e << YAML::Key << YamlText{"references"} << YAML::Value << YAML::BeginMap;
  for (const auto& o : s.plant.outputs) {
    e << YAML::Key << YamlText{o.name} << YAML::Value;
    schema::EmitSignal(e, s.references.at(o.name));
  }
  e << YAML::EndMap;

  auto& spec = const_cast<Scenario&>(s);  // the archives visit mutable fields; emitting only reads them
  const auto output_names = detail::Names(s.plant.outputs);
  schema::EmitArchive::EmitKeys(e, [&](schema::Archive& a) {
    a.Visit(schema::Map("simulation", [&](schema::Archive& b) { schema::Serialize(b, spec.simulation); }));
  });
  e << YAML::Key << YamlText{"controller"} << YAML::Value << YAML::BeginMap;
  std::visit(
      [&](const auto& spec) {
        e << YAML::Key << YamlText{"type"} << YAML::Value << YamlText{spec.kType};
        schema::EmitController(e, spec, s);  // its Serialize: controllers/<type>.cpp
      },
      s.controller);
  e << YAML::EndMap;
  detail::EmitEstimator(e, s);  // schema_estimator.cpp

  schema::EmitArchive::EmitKeys(e, [&](schema::Archive& a) {
    a.Visit(schema::Map("output", [&](schema::Archive& b) { schema::Serialize(b, spec.output, output_names); }));
    a.Visit(schema::Map("analysis", [&](schema::Archive& b) {
              schema::Serialize(b, spec.analysis, spec.plant.states);
            }).EmitIf(s.analysis.flying_qualities));
  });
  detail::EmitMission(e, s);  // seed, actuators, sensors, turbulence: schema_mission.cpp
  // mission, guidance: loader_flight_mission.cpp
  detail::EmitFlightMission(e, s);
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace uavmpc::scenario
