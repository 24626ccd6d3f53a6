// ToYaml: the effective scenario with every default filled in (uavmpc run --print-config).
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>

#include "controllers/context.hpp"
#include "flight_mission_schema.hpp"
#include "loader_detail.hpp"
#include "scenario/loader.hpp"
#include "schema_blocks.hpp"

namespace uavmpc::scenario {
namespace detail {

std::string Num(double v) {
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  return fmt::format("{}", v);
}

void EmitList(YAML::Emitter& e, const std::vector<double>& v) {
  e << YAML::Flow << YAML::BeginSeq;
  for (double x : v) e << Num(x);
  e << YAML::EndSeq;
}

void EmitHorizon(YAML::Emitter& e, const std::vector<double>& v) {
  if (v.size() == 1)
    e << Num(v[0]);
  else
    EmitList(e, v);
}

void EmitMatrix(YAML::Emitter& e, const Matrix& m) {
  e << YAML::BeginSeq;
  for (Index r = 0; r < m.rows(); ++r) {
    e << YAML::Flow << YAML::BeginSeq;
    for (Index c = 0; c < m.cols(); ++c) e << Num(m(r, c));
    e << YAML::EndSeq;
  }
  e << YAML::EndSeq;
}

void EmitModel(YAML::Emitter& e, const ModelSpec& m) {
  if (m.kind == ModelSpec::Kind::kTransferFunction) {
    e << YAML::Key << "transfer_function" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "numerator" << YAML::Value;
    EmitList(e, m.tf.numerator);
    e << YAML::Key << "denominator" << YAML::Value;
    EmitList(e, m.tf.denominator);
    e << YAML::Key << "dead_time" << YAML::Value << Num(m.tf.dead_time);
    e << YAML::EndMap;
  } else {
    e << YAML::Key << "state_space" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "A" << YAML::Value;
    EmitMatrix(e, m.A);
    e << YAML::Key << "B" << YAML::Value;
    EmitMatrix(e, m.B);
    e << YAML::Key << "C" << YAML::Value;
    EmitMatrix(e, m.C);
    e << YAML::Key << "D" << YAML::Value;
    EmitMatrix(e, m.D);
    e << YAML::Key << "input_delays" << YAML::Value;
    EmitList(e, m.input_delays);
    e << YAML::EndMap;
  }
}

void EmitSquare(YAML::Emitter& e, const Matrix& m) {
  if (m.isDiagonal(0.0)) {
    e << YAML::Flow << YAML::BeginSeq;
    for (Index i = 0; i < m.rows(); ++i) e << Num(m(i, i));
    e << YAML::EndSeq;
  } else {
    EmitMatrix(e, m);
  }
}

}  // namespace detail

namespace {
using namespace detail;

void EmitSignals(YAML::Emitter& e, const std::vector<SignalInfo>& v) {
  e << YAML::BeginSeq;
  for (const auto& s : v) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << s.name;
    if (!s.unit.empty()) e << YAML::Key << "unit" << YAML::Value << s.unit;
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
}

void EmitSignal(YAML::Emitter& e, const signals::Signal& s) {
  using K = signals::SignalComponent::Kind;
  auto one = [&](const signals::SignalComponent& c) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "type" << YAML::Value
      << (c.kind == K::kHeld ? "turbulence" : signals::ToString(c.kind));
    switch (c.kind) {
      case K::kConstant:
        e << YAML::Key << "value" << YAML::Value << Num(c.value);
        break;
      case K::kStep:
        e << YAML::Key << "time" << YAML::Value << Num(c.time) << YAML::Key << "value" << YAML::Value << Num(c.value);
        break;
      case K::kSequence:
        e << YAML::Key << "times" << YAML::Value;
        EmitList(e, c.times);
        e << YAML::Key << "values" << YAML::Value;
        EmitList(e, c.values);
        break;
      case K::kRamp:
        e << YAML::Key << "time" << YAML::Value << Num(c.time) << YAML::Key << "slope" << YAML::Value << Num(c.value);
        if (std::isfinite(c.duration)) e << YAML::Key << "duration" << YAML::Value << Num(c.duration);
        break;
      case K::kExponential:
        e << YAML::Key << "time" << YAML::Value << Num(c.time) << YAML::Key << "value" << YAML::Value << Num(c.value)
          << YAML::Key << "tau" << YAML::Value << Num(c.tau);
        break;
      case K::kDoublet:
        e << YAML::Key << "time" << YAML::Value << Num(c.time) << YAML::Key << "amplitude" << YAML::Value
          << Num(c.value) << YAML::Key << "width" << YAML::Value << Num(c.width);
        break;
      case K::kSegments:
        e << YAML::Key << "initial" << YAML::Value << Num(c.value) << YAML::Key << "segments" << YAML::Value
          << YAML::BeginSeq;
        for (const auto& sg : c.segments) {
          e << YAML::Flow << YAML::BeginMap << YAML::Key << "time" << YAML::Value << Num(sg.time) << YAML::Key << "type"
            << YAML::Value << signals::ToString(sg.kind) << YAML::Key << "value" << YAML::Value << Num(sg.value);
          if (sg.kind == signals::Segment::Kind::kRamp) e << YAML::Key << "duration" << YAML::Value << Num(sg.duration);
          if (sg.kind == signals::Segment::Kind::kExponential) e << YAML::Key << "tau" << YAML::Value << Num(sg.tau);
          e << YAML::EndMap;
        }
        e << YAML::EndSeq;
        break;
      case K::kHeld:  // only turbulence gusts are held sequences in a scenario
        e << YAML::Key << "gust" << YAML::Value << c.column << YAML::Key << "gain" << YAML::Value << Num(c.value);
        break;
      case K::kTable:
        e << YAML::Key << "file" << YAML::Value << c.source;
        if (!c.column.empty()) e << YAML::Key << "column" << YAML::Value << c.column;
        break;
    }
    e << YAML::EndMap;
  };
  const auto& parts = s.components();
  if (parts.empty()) {  // zero: written as the constant it reads back as (--print-config is idempotent)
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "type" << YAML::Value << "constant" << YAML::Key << "value"
      << YAML::Value << 0 << YAML::EndMap;
  } else if (parts.size() == 1) {
    one(parts[0]);
  } else {
    e << YAML::BeginSeq;
    for (const auto& c : parts) one(c);
    e << YAML::EndSeq;
  }
}

}  // namespace

std::string ToYaml(const Scenario& s) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << s.name;
  e << YAML::Key << "description" << YAML::Value << s.description;
  e << YAML::Key << "plant" << YAML::Value << YAML::BeginMap;
  EmitModel(e, s.plant.model);
  e << YAML::Key << "inputs" << YAML::Value;
  EmitSignals(e, s.plant.inputs);
  e << YAML::Key << "outputs" << YAML::Value;
  EmitSignals(e, s.plant.outputs);
  if (s.plant.model.kind == ModelSpec::Kind::kStateSpace) {
    e << YAML::Key << "states" << YAML::Value;
    EmitSignals(e, s.plant.states);
  }
  e << YAML::Key << "initial_state" << YAML::Value;
  EmitList(e, std::vector<double>(s.plant.initial_state.data(),
                                  s.plant.initial_state.data() + s.plant.initial_state.size()));
  e << YAML::Key << "initial_input" << YAML::Value;
  EmitList(e, std::vector<double>(s.plant.initial_input.data(),
                                  s.plant.initial_input.data() + s.plant.initial_input.size()));
  e << YAML::EndMap;

  e << YAML::Key << "disturbances" << YAML::Value << YAML::BeginSeq;
  for (const auto& d : s.disturbances) {
    e << YAML::BeginMap;
    e << YAML::Key << "name" << YAML::Value << d.name << YAML::Key << "unit" << YAML::Value << d.unit;
    if (!d.output.empty()) e << YAML::Key << "output" << YAML::Value << d.output;
    if (!d.input.empty()) e << YAML::Key << "input" << YAML::Value << d.input;
    if (!d.state.empty()) e << YAML::Key << "state" << YAML::Value << d.state;
    if (d.has_filter) {
      e << YAML::Key << "filter" << YAML::Value << YAML::BeginMap;
      EmitModel(e, d.filter);
      e << YAML::EndMap;
    }
    e << YAML::Key << "measured" << YAML::Value << d.measured;
    e << YAML::Key << "signal" << YAML::Value;
    EmitSignal(e, d.signal);
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;

  e << YAML::Key << "references" << YAML::Value << YAML::BeginMap;
  for (const auto& o : s.plant.outputs) {
    e << YAML::Key << o.name << YAML::Value;
    EmitSignal(e, s.references.at(o.name));
  }
  e << YAML::EndMap;

  auto& spec = const_cast<Scenario&>(s);  // the archives visit mutable fields; emitting only reads them
  const auto output_names = detail::Names(s.plant.outputs);
  schema::EmitArchive::EmitKeys(e, [&](schema::Archive& a) {
    a.Visit(schema::Map("simulation", [&](schema::Archive& b) { schema::Serialize(b, spec.simulation); }));
  });
  e << YAML::Key << "controller" << YAML::Value << YAML::BeginMap;
  std::visit(
      [&](const auto& spec) {
        e << YAML::Key << "type" << YAML::Value << spec.kType;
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
