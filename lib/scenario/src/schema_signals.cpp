// The signals of `references` and `disturbances[].signal` on the schema (schema.hpp): a number (a
// constant), one component, or a list of components. A component is a tagged union by `type`: one
// Serialize per type (the table kTypes below), chosen by the item's `type`, declares its keys for the
// unknown-key check, the parse, --print-config and the reference tables. What the keys read beyond
// the component itself (`initial`, a ramp's final `value`) is turned into the component's own form
// by the type's Finish; --print-config writes that form (a step's `initial` as a constant component
// beside it, a ramp by its slope), which reads back to the same signal.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "loader_detail.hpp"
#include "schema_blocks.hpp"

namespace uavmpc::scenario::schema {
namespace {
using K = signals::SignalComponent::Kind;
using Component = signals::SignalComponent;

/// What a component's keys read besides the component.
struct Extra {
  double initial = 0.0;                                           ///< step, ramp, exponential: the value before t0
  double final_value = std::numeric_limits<double>::quiet_NaN();  ///< ramp: `value`, the final value
};

Custom TypeKey(const char* type) {
  return Custom(
             "type", [](const Node&) {},  // read by ParseComponent, which chose these keys
             [type](YAML::Emitter& e) { e << YamlText{type}; })
      .Required()
      .Doc("the component's type");
}

auto StartTime(Component& c) {
  return Double("time", &c.time)
      .Check([](const double& v) { return v >= 0; }, "must be >= 0 s")
      .Doc("t0 [s], ≥ 0")
      .DefaultText("0");
}
auto PositiveSeconds(const char* name, double* field) {
  return Double(name, field).Check([](const double& v) { return v > 0; }, "must be > 0 s");
}
auto Initial(Extra& x) {
  return Double("initial", &x.initial)
      .EmitIf(false)  // written as a constant component beside this one
      .Doc("v0, the value before t0 (a constant component beside this one)")
      .DefaultText("0");
}

void Constant(Archive& a, Component& c, Extra&) {
  a.Visit(TypeKey("constant"));
  a.Visit(Double("value", &c.value).Required().Doc("c"));
}

void Step(Archive& a, Component& c, Extra& x) {
  a.Visit(TypeKey("step"));
  a.Visit(StartTime(c));
  a.Visit(Double("value", &c.value).Required().Doc("v from t0 on"));
  a.Visit(Initial(x));
}

void Sequence(Archive& a, Component& c, Extra&) {
  a.Visit(TypeKey("sequence"));
  a.Visit(DoubleList("times", &c.times)
              .Required()
              .Check([](const Node& n, const std::vector<double>& v) {
                if (v.empty()) n.Fail("must have at least one entry");
              })
              .Doc("t_i [s], strictly increasing"));
  a.Visit(DoubleList("values", &c.values)
              .Required()
              .Check([&c](const Node& values, const std::vector<double>& v) {
                if (c.times.size() != v.size())
                  values.Fail("must have as many entries as 'times' (" + std::to_string(c.times.size()) + ", got " +
                              std::to_string(v.size()) + ")");
              })
              .Doc("v_i on [t_i, t_{i+1}), 0 before t_0"));
}
void FinishSequence(const Node& n, Component& c, Extra&, std::vector<Component>&) {
  for (std::size_t i = 0; i < c.times.size(); ++i) {
    if (!std::isfinite(c.times[i]) || !std::isfinite(c.values[i])) n.Fail("times and values must be finite");
    if (i > 0 && c.times[i] <= c.times[i - 1]) n["times"].at(i).FailGot("times must be strictly increasing");
  }
}

void Ramp(Archive& a, Component& c, Extra& x) {
  a.Visit(TypeKey("ramp"));
  a.Visit(StartTime(c));
  a.Visit(Double("slope", &c.value).Doc("s [unit/s]; exactly one of `slope` and `value`").DefaultText(""));
  a.Visit(Double("value", &x.final_value)
              .EmitIf(false)  // written as the slope
              .Doc("or the final value v0 + s·T (needs `duration`)")
              .DefaultText(""));
  a.Visit(PositiveSeconds("duration", &c.duration)
              .EmitIf(std::isfinite(c.duration))
              .Doc("T [s] > 0: the ramp holds its value after t0 + T")
              .DefaultText("unbounded"));
  a.Visit(Initial(x));
}
void FinishRamp(const Node& n, Component& c, Extra& x, std::vector<Component>&) {
  const Node slope = n["slope"], value = n["value"];
  if (slope.defined() == value.defined()) n.Fail("a ramp needs exactly one of 'slope' or 'value'");
  if (value.defined()) {
    if (!n["duration"].defined()) value.Fail("a ramp given by its final 'value' needs a 'duration'");
    c.value = (x.final_value - x.initial) / c.duration;
  }
}

void Exponential(Archive& a, Component& c, Extra& x) {
  a.Visit(TypeKey("exponential"));
  a.Visit(StartTime(c));
  a.Visit(Double("value", &c.value).Required().Doc("v, approached from v0 from t0 on"));
  a.Visit(PositiveSeconds("tau", &c.tau).Required().Doc("τ [s] > 0"));
  a.Visit(Initial(x));
}

void Doublet(Archive& a, Component& c, Extra&) {
  a.Visit(TypeKey("doublet"));
  a.Visit(StartTime(c));
  a.Visit(Double("amplitude", &c.value).Required().Doc("A: +A on [t0, t0+w), −A on [t0+w, t0+2w)"));
  a.Visit(PositiveSeconds("width", &c.width).Required().Doc("w [s] > 0"));
}

/// One segment of a `segments` chain: a tagged union by its own `type`.
void Serialize(Archive& a, signals::Segment& s, const std::vector<signals::Segment>& before) {
  using SK = signals::Segment::Kind;
  const SK kind = s.kind;
  a.Visit(Custom(
              "type", [](const Node&) {},  // read by the segments key, which chose these keys
              [kind](YAML::Emitter& e) { e << YamlText{signals::ToString(kind)}; })
              .Required()
              .EmitAfter("time")
              .Doc("`step`, `ramp` or `exponential`"));
  a.Visit(Double("time", &s.time)
              .Required()
              .Check([](const Node& n, const double& v) {
                if (v < 0) n.FailGot("must be >= 0 s");
              })
              .Check([&before](const Node& n, const double& v) {
                if (!before.empty() && !(v > before.back().time))
                  n.FailGot("segment times must be strictly increasing");
              })
              .Doc("t_i [s], strictly increasing"));
  a.Visit(Double("value", &s.value).Required().Doc("v_i, the value the segment goes to"));
  if (kind == SK::kRamp)
    a.Visit(PositiveSeconds("duration", &s.duration)
                .Required()
                .EmitIf(kind == SK::kRamp)
                .Doc("`ramp`: the time it takes [s] > 0"));
  if (kind == SK::kExponential)
    a.Visit(PositiveSeconds("tau", &s.tau).Required().EmitIf(kind == SK::kExponential).Doc("`exponential`: τ [s] > 0"));
}

void Segments(Archive& a, Component& c, Extra&) {
  a.Visit(TypeKey("segments"));
  a.Visit(Double("initial", &c.value).Doc("v0, the value before the first segment").DefaultText("0"));
  a.Visit(Custom(
              "segments",
              [&c](const Node& list) {
                if (!list.defined()) list.Fail("is required but missing");
                list.RequireSequence();
                if (list.size() == 0) list.Fail("must have at least one segment");
                for (std::size_t i = 0; i < list.size(); ++i) {
                  const Node sn = list.at(i);
                  if (!sn.is_map()) sn.FailGot("must be a map with 'time', 'type' and 'value'");
                  signals::Segment s;
                  const Node st = sn.Required("type");
                  const std::string kind = st.AsString();
                  if (kind == "step")
                    s.kind = signals::Segment::Kind::kStep;
                  else if (kind == "ramp")
                    s.kind = signals::Segment::Kind::kRamp;
                  else if (kind == "exponential")
                    s.kind = signals::Segment::Kind::kExponential;
                  else
                    st.FailGot("must be one of step, ramp, exponential");
                  ParseArchive::Parse(sn, [&](Archive& b) { Serialize(b, s, c.segments); });
                  c.segments.push_back(s);
                }
              },
              [&c](YAML::Emitter& e) {
                e << YAML::BeginSeq;
                for (auto& s : c.segments)
                  EmitArchive::EmitMap(
                      e, [&](Archive& b) { Serialize(b, s, {}); }, true);
                e << YAML::EndSeq;
              })
              .Required()
              .Doc("the chain `{time, type, value, duration | tau}`, each segment starting from the value reached"));
}

void Table(Archive& a, Component& c, Extra&) {
  a.Visit(TypeKey("table"));
  a.Visit(String("file", &c.source).Required().Doc("a CSV file, relative to the scenario file: rows `t, value`"));
  a.Visit(String("column", &c.column)
              .EmitIf(!c.column.empty())
              .Doc("the header name of the value column")
              .DefaultText("the second column"));
}
void FinishTable(const Node& n, Component& c, Extra&, std::vector<Component>&) {
  const Node file = n["file"];
  detail::ReadSignalTable(file, detail::ScenarioRelativePath(file, c.source), c.column, c.times, c.values);
}

void Turbulence(Archive& a, Component& c, Extra&) {
  a.Visit(TypeKey("turbulence"));
  a.Visit(String("gust", &c.column)
              .Required()
              .OneOf({"u", "v", "w", "p", "r"}, "must be one of u, v, w, p, r")
              .Doc("the gust of the `turbulence:` block: `u v w` [m/s], `p r` [rad/s]"));
  a.Visit(Double("gain", &c.value).Doc("k, to the disturbance's unit").DefaultText("1"));
}

/// A component type: its name, kind, keys, what runs after its keys are read, and whether the
/// unknown-type message lists it (turbulence is for disturbances only and named there).
struct Type {
  const char* name;
  K kind;
  void (*keys)(Archive&, Component&, Extra&);
  void (*finish)(const Node&, Component&, Extra&, std::vector<Component>&);
  bool listed;
};
constexpr Type kTypes[] = {
    {"constant", K::kConstant, Constant, nullptr, true},          {"step", K::kStep, Step, nullptr, true},
    {"sequence", K::kSequence, Sequence, FinishSequence, true},   {"ramp", K::kRamp, Ramp, FinishRamp, true},
    {"exponential", K::kExponential, Exponential, nullptr, true}, {"doublet", K::kDoublet, Doublet, nullptr, true},
    {"segments", K::kSegments, Segments, nullptr, true},          {"table", K::kTable, Table, FinishTable, true},
    {"turbulence", K::kHeld, Turbulence, nullptr, false},
};

Component ParseComponent(const Node& n, std::vector<Component>& extra) {
  Component c;
  if (n.is_scalar()) {
    c.kind = K::kConstant;
    c.value = n.AsFinite();
    return c;
  }
  if (!n.is_map()) n.FailGot("must be a number or a map with 'type'");
  const std::string type = n.Required("type").AsString();
  const Type* t = nullptr;
  for (const Type& candidate : kTypes)
    if (type == candidate.name) t = &candidate;
  if (t == nullptr) {
    std::string names;
    for (const Type& candidate : kTypes)
      if (candidate.listed) names += std::string(names.empty() ? "" : ", ") + candidate.name;
    n["type"].FailGot("must be one of " + names);
  }
  c.kind = t->kind;
  Extra x;
  if (t->kind == K::kHeld) c.value = 1.0;  // the gain's default
  ParseArchive::Parse(n, [&](Archive& a) { t->keys(a, c, x); });
  if (t->finish) t->finish(n, c, x, extra);
  if ((t->kind == K::kStep || t->kind == K::kExponential) && x.initial != 0.0) c.value -= x.initial;
  if (x.initial != 0.0) {
    Component base;
    base.kind = K::kConstant;
    base.value = x.initial;
    extra.push_back(base);
  }
  if (t->kind == K::kHeld) {  // filled in when the run is built (the values here are a placeholder)
    c.source = "turbulence";
    c.width = 1.0;
    c.values = {0.0};
  }
  return c;
}

}  // namespace

signals::Signal ParseSignal(const Node& n) {
  std::vector<Component> parts;
  if (n.is_sequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) {
      auto c = ParseComponent(n.at(i), parts);
      parts.push_back(c);
    }
  } else {
    auto c = ParseComponent(n, parts);
    parts.push_back(c);
  }
  return signals::Signal(parts);
}

void EmitSignal(YAML::Emitter& e, const signals::Signal& s) {
  auto one = [&](const Component& component) {
    Component c = component;  // the emitting archive only reads it
    Extra x;
    for (const Type& t : kTypes)
      if (t.kind == c.kind)
        return EmitArchive::EmitMap(
            e, [&](Archive& a) { t.keys(a, c, x); }, true);
  };
  const auto& parts = s.components();
  if (parts.empty()) {  // zero: written as the constant it reads back as (--print-config is idempotent)
    e << YAML::Flow << YAML::BeginMap << YAML::Key << YamlText{"type"} << YAML::Value << YamlText{"constant"}
      << YAML::Key << YamlText{"value"} << YAML::Value << 0 << YAML::EndMap;
  } else if (parts.size() == 1) {
    one(parts[0]);
  } else {
    e << YAML::BeginSeq;
    for (const auto& c : parts) one(c);
    e << YAML::EndSeq;
  }
}

std::vector<std::pair<std::string, Keys>> SignalTypeBlocks() {
  std::vector<std::pair<std::string, Keys>> out;
  for (const Type& t : kTypes)
    out.emplace_back(std::string("signal.") + t.name, [&t](Archive& a) {
      Component c;
      c.kind = t.kind;
      Extra x;
      t.keys(a, c, x);
    });
  return out;
}

}  // namespace uavmpc::scenario::schema
