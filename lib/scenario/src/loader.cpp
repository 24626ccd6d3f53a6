#include "scenario/loader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <variant>

#include <fmt/format.h>

#include "controllers/context.hpp"
#include "core/error.hpp"
#include "core/linalg.hpp"
#include "core/text.hpp"
#include "flight_mission_schema.hpp"
#include "loader_detail.hpp"
#include "models/continuous_lti.hpp"
#include "scenario/build.hpp"
#include "scenario/limits.hpp"
#include "schema_blocks.hpp"
#include "yaml_checks.hpp"
#include "yaml_node.hpp"

namespace uavmpc::scenario {
using detail::Context;
using detail::Node;

ScenarioError::ScenarioError(std::string location, std::string path, std::string message)
    : std::runtime_error(Abbreviate(location, 400) + ": " + (path.empty() ? "" : Abbreviate(path, 400) + ": ") +
                         Abbreviate(message, 4000)),
      location_(std::move(location)),
      path_(std::move(path)),
      message_(std::move(message)) {}

int EditDistance(const std::string& a, const std::string& b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

namespace {
std::string Suggest(const std::string& name, const std::vector<std::string>& candidates) {
  std::string best;
  int best_d = 1 << 30;
  for (const auto& c : candidates) {
    const int d = EditDistance(name, c);
    if (d < best_d) best_d = d, best = c;
  }
  std::string msg;
  if (!best.empty() && best_d <= std::max<int>(2, static_cast<int>(name.size()) / 3))
    msg = "; did you mean '" + best + "'?";
  else if (!candidates.empty()) {
    msg = "; known:";
    for (const auto& c : candidates) msg += " " + c;
  }
  return msg;
}

}  // namespace

std::string detail::SuggestName(const std::string& name, const std::vector<std::string>& candidates) {
  return Suggest(name, candidates);
}

namespace {
// ---------------------------------------------------------------------------------------------
// Models
/// [A-Za-z_][A-Za-z0-9_]*, by a loop (std::regex recurses per character and overflows the stack on
/// a long name).
bool IsIdentifier(const std::string& s) {
  auto letter = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; };
  if (s.empty() || !letter(s[0])) return false;
  return std::all_of(s.begin() + 1, s.end(), [&](char c) { return letter(c) || (c >= '0' && c <= '9'); });
}

Index ModelInputs(const ModelSpec& m) { return m.kind == ModelSpec::Kind::kTransferFunction ? 1 : m.B.cols(); }
Index ModelOutputs(const ModelSpec& m) { return m.kind == ModelSpec::Kind::kTransferFunction ? 1 : m.C.rows(); }

// ---------------------------------------------------------------------------------------------
// Signals
// ---------------------------------------------------------------------------------------------
}  // namespace

HorizonValues detail::ParseHorizon(const Node& n, bool allow_inf) {
  HorizonValues v = n.AsDoubleList();
  if (v.empty()) n.Fail("must have at least one entry");
  for (double x : v)
    if (!allow_inf && !std::isfinite(x)) n.FailGot("must be finite");
  return v;
}

namespace {

/// A weight-like matrix: a number (times I), a list (the diagonal) or a list of rows; finite,
/// symmetric, positive semidefinite.
Matrix ParseSquare(const Node& n, Index size, const char* what) {
  Matrix M;
  if (n.is_scalar()) {
    M = n.AsFinite() * Matrix::Identity(size, size);
  } else if (n.is_sequence() && n.size() > 0 && !n.at(0).is_sequence()) {
    const auto v = n.AsDoubleList();
    if (static_cast<Index>(v.size()) != size)
      n.Fail(fmt::format("{} as a diagonal needs {} entries (got {})", what, size, v.size()));
    M = Eigen::Map<const Vector>(v.data(), size).asDiagonal();
  } else {
    M = n.AsMatrix();
    if (M.rows() != size || M.cols() != size)
      n.Fail(fmt::format("{} must be {}x{} (got {}x{})", what, size, size, M.rows(), M.cols()));
  }
  if (!M.allFinite()) n.FailGot(std::string(what) + " must be finite");
  if ((M - M.transpose()).norm() > 1e-12 * (1 + M.norm())) n.Fail(std::string(what) + " must be symmetric");
  if (linalg::SymmetricEigenDecompose(M).values.minCoeff() < -1e-12 * (1 + M.norm()))
    n.Fail(std::string(what) + " must be positive semidefinite");
  return M;
}

/// The controller block by its type: the registry's alternatives (controller_spec.hpp) in order.
template <std::size_t I>
bool ParseControllerOfType(const std::string& type, const Node& ctrl, Scenario& s, const Node& root) {
  if constexpr (I < std::variant_size_v<ControllerSpec>) {
    using Spec = std::variant_alternative_t<I, ControllerSpec>;
    if (type != Spec::kType) return ParseControllerOfType<I + 1>(type, ctrl, s, root);
    Spec spec;
    schema::ParseController(ctrl, spec, s, root);  // its Serialize: controllers/<type>.cpp
    s.controller = std::move(spec);
    return true;
  } else {
    return false;
  }
}

/// "dmc, laguerre, …": every controller type, in the registry's order.
template <std::size_t I>
std::string ControllerTypeList() {
  if constexpr (I < std::variant_size_v<ControllerSpec>) {
    const std::string rest = ControllerTypeList<I + 1>();
    return std::string(std::variant_alternative_t<I, ControllerSpec>::kType) + (rest.empty() ? "" : ", " + rest);
  } else {
    return "";
  }
}

/// Dead times and input delays are held as that many samples of history: bounded here, where the
/// sample time is known (limits::kMaxDelaySamples), before any buffer of that length is made.
void CheckDelays(const Node& root, const Scenario& s) {
  const double dt = s.simulation.sample_time;
  detail::CheckModelDelays(root["plant"], s.plant.model, dt);
  for (std::size_t j = 0; j < s.disturbances.size(); ++j)
    if (s.disturbances[j].has_filter)
      detail::CheckModelDelays(root["disturbances"].at(j)["filter"], s.disturbances[j].filter, dt);
}

/// controller.model (every type but pid): the design model, read before the controller's block so
/// that the type's checks and design see it (ControllerContext::model; DesignModelKey emits it).
void ParseDesignModel(const Node& ctrl, const std::string& type, Scenario& s) {
  const Node model = ctrl["model"];
  if (!model.defined()) return;
  if (type == PidSpec::kType)
    model.Fail("is not used by pid: its gains are given, it is designed from no model (remove it)");
  if (!model.is_map()) model.FailGot("must be a map with transfer_function or state_space");
  ModelSpec m = detail::ParseModelSpec(model, "controller.model");
  detail::CheckModelDelays(model, m, s.simulation.sample_time);
  const Index nu = static_cast<Index>(s.plant.inputs.size()), ny = static_cast<Index>(s.plant.outputs.size());
  if (ModelInputs(m) != nu || ModelOutputs(m) != ny)
    model.Fail(fmt::format("must have the plant's {} input(s) and {} output(s) (got {} and {})", nu, ny, ModelInputs(m),
                           ModelOutputs(m)));
  s.controller_model = std::move(m);
}

/// A design model apart from the plant, for a controller or estimator that reads the plant's
/// states (x_m fed back, or x̂ named by plant.states): its states must be the plant's.
void CheckDesignStates(const Node& root, const Scenario& s) {
  if (!s.controller_model) return;
  const auto* laguerre = std::get_if<LaguerreSpec>(&s.controller);
  const bool feeds_back =
      std::holds_alternative<LqrSpec>(s.controller) || std::holds_alternative<RhlqSpec>(s.controller) ||
      std::holds_alternative<MpcSpec>(s.controller) || std::holds_alternative<PathMpcSpec>(s.controller) ||
      (laguerre && laguerre->state == "measured");
  const Node at = root["controller"]["model"];
  const Index n_plant = ToLti(s.plant.model).model.num_states();
  const Index n_model = ToLti(*s.controller_model).model.num_states();
  if (feeds_back && n_model != n_plant)
    at.Fail(fmt::format(
        "has {} state(s) but the plant has {}: the {} controller feeds back the plant's states, so its model "
        "must have the same states (a state-feedback design on other states needs state: observer or a dmc)",
        n_model, n_plant, ControllerType(s.controller)));
  if (s.estimator.enabled && (s.controller_model->kind != ModelSpec::Kind::kStateSpace || n_model != n_plant))
    at.Fail(
        fmt::format("the estimator is designed on it and estimates the plant's {} named state(s): it must be a "
                    "state_space model with {} states",
                    n_plant, n_plant));
}

}  // namespace

/// The scenario's top-level keys (docs/scenario-schema.md): each declared once, in the order they are read
/// (a key's checks may use the keys before it) and written by --print-config.
void schema::SerializeScenario(Archive& a, Scenario& s) {
  const Node root = a.node();
  const bool parsing = a.parsing();
  a.Visit(Custom(
              "name",
              [&s](const Node& n) {
                s.name = n.defined() ? n.AsString() : "";
                if (s.name.empty()) {
                  const std::string stem = s.source.substr(s.source.find_last_of('/') + 1);
                  s.name = stem.substr(0, stem.find_last_of('.'));
                }
              },
              [&s](YAML::Emitter& e) {
                e << YamlText{s.name, true};
              })
              .Doc("scenario name")
              .DefaultText("the file name without extension"));
  a.Visit(Custom(
              "description", [&s](const Node& n) { s.description = n.defined() ? n.AsString() : ""; },
              [&s](YAML::Emitter& e) {
                e << YamlText{s.description, true};
              })
              .Doc("free text")
              .DefaultText("`\"\"`"));
  // The signal names so far (inputs, outputs, then disturbances): unique. The keys' closures run
  // within this call (each archive visits a key at once), so they take this function's locals by
  // reference.
  std::vector<std::string> names;
  a.Visit(Map("plant", [&s](Archive& b) { Serialize(b, s.plant); })  // schema_model.cpp
              .Required()
              .Then([&s, &names](const Node& plant) {
                // Build the model once here so that any remaining inconsistency is reported at the plant.
                try {
                  if (s.plant.model.kind == ModelSpec::Kind::kTransferFunction)
                    models::ToStateSpace(s.plant.model.tf);
                  else
                    models::ContinuousLti(s.plant.model.A, s.plant.model.B, s.plant.model.C, s.plant.model.D);
                } catch (const InvalidArgument& e) {
                  plant.Fail(e.what());
                }
                for (const auto& i : s.plant.inputs) names.push_back(i.name);
                for (const auto& o : s.plant.outputs) names.push_back(o.name);
                std::set<std::string> seen;
                for (const auto& n : names)
                  if (!seen.insert(n).second)
                    plant.Fail("signal names must be unique across inputs and outputs (got '" + n + "' twice)");
              })
              .Doc("the plant (below)"));
  a.Visit(DisturbancesKey(s, parsing ? &names : nullptr));  // schema_blocks.cpp
  a.Visit(Custom(
              "references",
              [&s](const Node& refs) {
                const auto outs = detail::Names(s.plant.outputs);
                for (const auto& o : outs) s.references[o] = signals::Signal();
                refs.RequireMap();
                for (const auto& key : refs.keys()) {
                  const Node v = refs[key];
                  if (std::find(outs.begin(), outs.end(), key) == outs.end())
                    v.Fail("unknown output (references are keyed by output name)" + Suggest(key, outs));
                  s.references[key] = ParseSignal(v);  // schema_signals.cpp
                }
              },
              [&s](YAML::Emitter& e) {
                e << YAML::BeginMap;
                for (const auto& o : s.plant.outputs) {
                  e << YAML::Key << YamlText{o.name} << YAML::Value;
                  EmitSignal(e, s.references.at(o.name));
                }
                e << YAML::EndMap;
              })
              .Doc("map output name → signal (below)")
              .DefaultText("0 for every output"));
  a.Visit(Map("simulation", [&s](Archive& b) { Serialize(b, s.simulation); })
              .Required()
              .Then([&s, &root](const Node&) { CheckDelays(root, s); })
              .Doc("duration, sample time, integrator (see `simulation`)"));
  a.Visit(Custom(
              "controller",
              [&s, &root](const Node& ctrl) {
                if (!ctrl.defined()) ctrl.Fail("is required but missing");
                if (!ctrl.is_map()) ctrl.FailGot("must be a map");
                const Node type = ctrl.Required("type");
                ParseDesignModel(ctrl, type.AsString(), s);
                if (!ParseControllerOfType<0>(type.AsString(), ctrl, s, root))
                  type.FailGot("unknown controller type; available: " + ControllerTypeList<0>());
              },
              [&s](YAML::Emitter& e) {
                e << YAML::BeginMap;
                std::visit(
                    [&](const auto& spec) {
                      e << YAML::Key << YamlText{"type"} << YAML::Value << YamlText{spec.kType};
                      EmitController(e, spec, s);  // its Serialize: controllers/<type>.cpp
                    },
                    s.controller);
                e << YAML::EndMap;
              })
              .Required()
              .Doc("the controller, by `type` (below)"));
  Key estimator = detail::EstimatorKey(s);  // schema_estimator.cpp
  estimator.meaning_literal = "a Kalman filter of the plant model's states (see `estimator`)";
  estimator.default_text = [] { return std::string("none"); };
  a.Visit(estimator);
  if (parsing) CheckDesignStates(root, s);
  const auto output_names = detail::Names(s.plant.outputs);
  a.Visit(Map("output", [&s, &output_names](Archive& b) { Serialize(b, s.output, output_names); })
              .Doc("options of the summary's indices (see `output`)")
              .DefaultText(""));
  a.Visit(Map("analysis", [&s](Archive& b) { Serialize(b, s.analysis, s.plant.states); })
              .EmitIf(s.analysis.flying_qualities)
              .Doc("inputs of `uavmpc analyze` (flying qualities)")
              .DefaultText("none"));
  Serialize(a, s.mission, s);  // seed, actuators, sensors, turbulence, faults: schema_mission.cpp
  if (parsing) detail::CheckMissionSignals(root, s);
  a.Visit(Map("mission", [&s](Archive& b) { Serialize(b, s.flight_mission, s.plant.outputs); })
              .Optional(&s.flight_mission.enabled)
              .Doc("a flight-path mission: airspeed, wind, start, bank output, path, obstacles, intruders (see "
                   "`mission`; [missions.md](missions.md#flight-path-missions-mission-guidance-libmission))")
              .DefaultText("none"));
  a.Visit(Map("guidance", [&s](Archive& b) { Serialize(b, s.guidance); })
              .Optional(&s.guidance.enabled)
              .Doc("the outer loop of a mission: L1 guidance writing the bank reference (see `guidance`)")
              .DefaultText("none"));
  if (parsing) detail::CheckFlightMission(root, s);  // loader_flight_mission.cpp
}

namespace {
Scenario Parse(const YAML::Node& yaml, const Context& ctx) {
  const Node root(yaml, "", &ctx, YAML::Mark());
  if (!root.is_map()) root.FailGot("the scenario must be a map of keys");
  Scenario s;
  s.source = ctx.file;
  schema::ParseArchive::Parse(root, [&](schema::Archive& a) { schema::SerializeScenario(a, s); });
  s.input_files.push_back(ctx.file);
  s.input_files.insert(s.input_files.end(), ctx.inputs.begin(), ctx.inputs.end());
  return s;
}

/// "a.b[0].c" (or a.b.0.c) → {a, b, 0, c}.
std::vector<std::string> KeyParts(const std::string& key) {
  std::vector<std::string> parts;
  std::string cur;
  for (char ch : key) {
    if (ch == '.' || ch == '[' || ch == ']') {
      if (!cur.empty()) parts.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  if (!cur.empty()) parts.push_back(cur);
  return parts;
}

/// yaml-cpp's message, with its depth guard's "bad file" said plainly.
std::string YamlSyntaxMessage(const YAML::Exception& e) {
  if (e.msg == "bad file")
    return fmt::format("nested too deeply for the YAML reader (a scenario nests at most {} levels)",
                       limits::kMaxNesting);
  return "YAML syntax error: " + e.msg;
}

/// A key-path part that is a list index (digits only): its value, saturated at SIZE_MAX beyond nine
/// digits (no list is that long; std::stoul would throw out_of_range). nullopt for a map key.
std::optional<std::size_t> ListIndex(const std::string& part) {
  if (part.empty() || !std::all_of(part.begin(), part.end(), [](unsigned char c) { return std::isdigit(c) != 0; }))
    return std::nullopt;
  if (part.size() > 9) return std::numeric_limits<std::size_t>::max();
  return static_cast<std::size_t>(std::stoul(part));
}

/// Applies "a.b[0].c=value" (or a.b.0.c) to the tree; records the normalised path.
void ApplyOverride(YAML::Node& root, const std::string& arg, Context& ctx) {
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ScenarioError("--set " + arg, "", "an override must read key.path=value");
  const std::string key = arg.substr(0, eq), value = arg.substr(eq + 1);
  YAML::Node parsed;
  detail::CheckText(value, "--set " + arg);
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw ScenarioError("--set " + arg, key, "the value is not valid YAML: " + YamlSyntaxMessage(e));
  }
  detail::CheckTree(parsed, "--set " + arg, "--set " + arg);
  const std::vector<std::string> parts = KeyParts(key);
  if (parts.empty()) throw ScenarioError("--set " + arg, "", "an override must read key.path=value");
  std::string norm;
  YAML::Node node;
  node.reset(root);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& p = parts[i];
    const std::optional<std::size_t> index = ListIndex(p);
    const bool last = i + 1 == parts.size();
    if (index) {
      if (!node.IsSequence() || *index >= node.size())
        throw ScenarioError("--set " + arg, norm,
                            node.IsSequence()
                                ? "has no element " + Abbreviate(p) + " (it has " + std::to_string(node.size()) + ")"
                                : "is not a list, so it has no element " + Abbreviate(p));
      norm += "[" + p + "]";
      if (last) {
        node[*index] = parsed;
      } else {
        YAML::Node next;
        next.reset(node[*index]);
        node.reset(next);
      }
    } else {
      if (node.IsDefined() && !node.IsNull() && !node.IsMap())
        throw ScenarioError("--set " + arg, norm, "is not a map, so it has no key '" + p + "'");
      norm += (norm.empty() ? "" : ".") + p;
      if (last) {
        node[p] = parsed;
      } else {
        if (!node[p].IsDefined() || node[p].IsNull()) node[p] = YAML::Node(YAML::NodeType::Map);
        YAML::Node next;
        next.reset(node[p]);
        node.reset(next);
      }
    }
  }
  ctx.overrides[norm] = arg;
}

/// The checked YAML tree of a scenario text. Throws ScenarioError.
YAML::Node LoadTree(const std::string& text, const std::string& source) {
  detail::CheckText(text, source);
  YAML::Node yaml;
  try {
    yaml = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(source + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1), "",
                        YamlSyntaxMessage(e));
  }
  if (!yaml.IsDefined() || yaml.IsNull()) throw ScenarioError(source + ":1:1", "", "the scenario is empty");
  detail::CheckTree(yaml, source);
  return yaml;
}

/// Applies the overrides to the tree (in place) and validates it.
Scenario ParseTree(YAML::Node& yaml, const std::string& source, const std::vector<std::string>& overrides) {
  Context ctx;
  ctx.file = source;
  for (const auto& o : overrides) ApplyOverride(yaml, o, ctx);
  try {
    return Parse(yaml, ctx);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(source, "", std::string("YAML error: ") + e.msg);
  }
}

Scenario LoadFromText(const std::string& text, const std::string& source, const std::vector<std::string>& overrides) {
  YAML::Node yaml = LoadTree(text, source);
  return ParseTree(yaml, source, overrides);
}

/// What an override list changes: the text before each '=' (the whole argument without one), in order.
std::vector<std::string> OverrideKeys(const std::vector<std::string>& overrides) {
  std::vector<std::string> keys;
  keys.reserve(overrides.size());
  for (const auto& o : overrides) keys.push_back(o.substr(0, o.find('=')));
  return keys;
}

}  // namespace

namespace detail {  // the shared helpers for the schema files (loader_detail.hpp; SuggestName above)
bool IsIdentifier(const std::string& s) { return scenario::IsIdentifier(s); }
void CheckModelDelays(const Node& at, const ModelSpec& m, double sample_time) {
  auto check = [sample_time](const Node& key, double delay) {
    if (delay / sample_time > limits::kMaxDelaySamples)
      key.Fail(
          fmt::format("{} s is {:.3g} samples of {} s; a delay is at most {:.0f} samples (docs/reliability.md, "
                      "Limits)",
                      MessageNumber(delay), delay / sample_time, MessageNumber(sample_time), limits::kMaxDelaySamples));
  };
  if (m.kind == ModelSpec::Kind::kTransferFunction)
    check(at["transfer_function"]["dead_time"], m.tf.dead_time);
  else if (m.kind == ModelSpec::Kind::kTransferMatrix)
    for (double d : m.channels ? m.channels->input_delays : m.input_delays)
      check(at["transfer_function"]["dead_time"], d);
  else
    for (double d : m.input_delays) check(at["state_space"]["input_delays"], d);
}

std::vector<std::string> Names(const std::vector<SignalInfo>& signals) {
  std::vector<std::string> out;
  for (const auto& x : signals) out.push_back(x.name);
  return out;
}
ModelSpec ParseModelSpec(const Node& parent, const char* what) {
  ModelSpec m;
  schema::ParseArchive::Parse(parent, [&](schema::Archive& a) { schema::Serialize(a, m, what); });
  return m;
}
Index ModelInputs(const ModelSpec& m) { return scenario::ModelInputs(m); }
Index ModelOutputs(const ModelSpec& m) { return scenario::ModelOutputs(m); }

Matrix ParseSquareMatrix(const Node& n, Index size, const char* what) { return ParseSquare(n, size, what); }
}  // namespace detail

Scenario LoadScenarioText(const std::string& text, const std::string& source_name,
                          const std::vector<std::string>& overrides) {
  return LoadFromText(text, source_name, overrides);
}

struct ScenarioLoader::Tree {
  YAML::Node root;
  std::vector<std::string> keys;  ///< the override keys applied to root, in order
  int loads = 0;                  ///< Load calls on root since it was parsed
};

ScenarioLoader::ScenarioLoader(std::string text, std::string source_name)
    : text_(std::move(text)), source_(std::move(source_name)) {}
ScenarioLoader::~ScenarioLoader() = default;
ScenarioLoader::ScenarioLoader(ScenarioLoader&&) noexcept = default;
ScenarioLoader& ScenarioLoader::operator=(ScenarioLoader&&) noexcept = default;

Scenario ScenarioLoader::Load(const std::vector<std::string>& overrides) {
  std::vector<std::string> keys = OverrideKeys(overrides);
  if (tree_ && (tree_->keys != keys || tree_->loads >= kLoadsPerParse)) tree_.reset();
  if (!tree_) tree_ = std::make_unique<Tree>(Tree{LoadTree(text_, source_), std::move(keys), 0});
  ++tree_->loads;
  try {
    return ParseTree(tree_->root, source_, overrides);
  } catch (...) {
    tree_.reset();  // an override may have stopped half-way: the next call parses the text again
    throw;
  }
}

std::optional<std::string> ScalarAtKeyPath(const std::string& yaml_text, const std::string& key_path) {
  const std::vector<std::string> parts = KeyParts(key_path);
  if (parts.empty()) return std::nullopt;
  YAML::Node node;
  try {
    node = YAML::Load(yaml_text);
  } catch (const YAML::Exception&) {
    return std::nullopt;
  }
  for (const auto& p : parts) {
    const std::optional<std::size_t> index = ListIndex(p);
    YAML::Node next;
    if (index) {
      if (!node.IsSequence() || *index >= node.size()) return std::nullopt;
      next.reset(node[*index]);
    } else {
      if (!node.IsMap() || !node[p].IsDefined()) return std::nullopt;
      next.reset(node[p]);
    }
    node.reset(next);
  }
  if (!node.IsScalar()) return std::nullopt;
  return node.Scalar();
}

std::string ReadScenarioText(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ScenarioError(path, "", "is a directory, not a scenario file");
  const std::optional<std::string> text = detail::ReadBounded(path, limits::kMaxFileBytes);
  if (!text) throw ScenarioError(path, "", "cannot open the scenario file");
  if (text->size() > limits::kMaxFileBytes)  // read no further than that (a FIFO or a device has no size)
    throw ScenarioError(path, "",
                        fmt::format("the file has more than {} bytes, the limit of a scenario file "
                                    "(docs/reliability.md, Limits)",
                                    limits::kMaxFileBytes));
  return *text;
}

Scenario LoadScenarioFile(const std::string& path, const std::vector<std::string>& overrides) {
  return LoadFromText(ReadScenarioText(path), path, overrides);
}

}  // namespace uavmpc::scenario
