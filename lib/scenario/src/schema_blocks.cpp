// The schema of the shared blocks (qp, soft limits) and of `simulation`, `output`, `analysis`.
#include "schema_blocks.hpp"

#include <fmt/format.h>
#include <algorithm>

#include "core/error.hpp"
#include "core/text.hpp"
#include "loader_detail.hpp"
#include "models/continuous_lti.hpp"
#include "scenario/limits.hpp"

namespace uavmpc::scenario::schema {

void Serialize(Archive& a, QpSpec& qp) {
  a.Visit(Int("max_iterations", &qp.max_iterations).AtLeast(1, "must be >= 1").Doc("active-set iterations per solve"));
  a.Visit(Double("tolerance", &qp.tolerance).Positive("must be > 0").Doc("primal feasibility tolerance"));
  a.Visit(Choice<control::QpFallback>("fallback", &qp.fallback,
                                      {{"hold", control::QpFallback::kHold}, {"clip", control::QpFallback::kClip}},
                                      "must be 'hold' or 'clip'")
              .Doc("on an infeasible QP or the iteration limit: `hold` (no move) or `clip` (the unconstrained move "
                   "clipped to the limits)"));
}

void Serialize(Archive& a, SoftLimitsSpec& soft) {
  a.Visit(Bool("soft_output_limits", &soft.soft_output_limits)
              .Doc("output limits softened by one slack ε ≥ 0 with cost ρ ε + ½σ ε²"));
  a.Visit(Double("soft_penalty", &soft.soft_penalty).Positive("must be > 0").Doc("ρ (exact penalty) > 0"));
  a.Visit(Double("soft_quadratic_penalty", &soft.soft_quadratic_penalty).Positive("must be > 0").Doc("σ > 0"));
}

void Serialize(Archive& a, TargetSpec& target, const std::vector<std::string>& outputs) {
  a.Visit(Map("target", [&](Archive& t) {
    t.Visit(Bool("enabled", &target.enabled)
                .Doc("the steady-state target layer (the paper's Fig. 1): each sample, the closest steady state "
                     "the input and output limits allow replaces the reference, and the trace gets target_<y>"));
    t.Visit(PerSignal<double>("output_weight", &target.output_weight, outputs,
                              [](const Node& v) {
                                const double w = v.AsFinite();
                                if (!(w > 0)) v.FailGot("must be > 0");
                                return w;
                              })
                .Form(PerSignalForm::kNumberOrList)
                .Initial(1.0)
                .Doc("the target's weight per output (> 0): which set-points it favours when not all can be held"));
  }));
}

namespace {
void Serialize(Archive& a, ode::IntegratorSettings& is) {
  a.Visit(Choice<ode::Method>("method", &is.method,
                              {{"auto", ode::Method::kAuto},
                               {"bdf", ode::Method::kBdf},
                               {"adams", ode::Method::kAdams},
                               {"zoh", ode::Method::kZoh}},
                              "must be 'auto', 'bdf', 'adams' or 'zoh'")
              .Doc("`auto` (zoh for an LTI plant without actuator states, bdf otherwise), CVODE's `bdf` or "
                   "`adams`, or `zoh`: the exact zero-order-hold propagation of the LTI plant (the mission "
                   "plant: its lateral part exact, the kinematics by RK4 sub-steps <= max_step); "
                   "docs/simulator.md"));
  a.Visit(Double("rtol", &is.relative_tolerance).Positive("must be > 0").Doc("CVODE's relative tolerance"));
  a.Visit(Double("atol", &is.absolute_tolerance).Positive("must be > 0").Doc("CVODE's absolute tolerance"));
  a.Visit(Scalar<long>("max_steps", &is.max_steps)
              .AtLeast(1, "must be >= 1")
              .Doc("internal steps per integration interval"));
  a.Visit(Double("max_step", &is.max_step_size)
              .AtLeast(0.0, "must be >= 0 s (0: no limit)")
              .Doc("largest internal step [s]; 0: no limit (zoh: the mission kinematics' RK4 sub-step, "
                   "0: 0.005 s)"));
}
}  // namespace

void Serialize(Archive& a, SimulationSpec& sim) {
  a.Visit(Double("duration", &sim.duration).Required().Positive("must be > 0 s").Doc("T [s] > 0"));
  a.Visit(Double("sample_time", &sim.sample_time)
              .Required()
              .Positive("must be > 0 s")
              .Check([&sim](const Node& n, const double& dt) {
                if (dt > sim.duration)
                  n.Fail(fmt::format("must not exceed the duration {} s (got {})", sim.duration, dt));
                if (sim.duration / dt > limits::kMaxSamples)
                  n.Fail(
                      fmt::format("gives {:.3g} samples of the duration {} s; a run has at most {:.0f} samples "
                                  "(docs/reliability.md, Limits)",
                                  sim.duration / dt, MessageNumber(sim.duration), limits::kMaxSamples));
              })
              .Doc("Δt [s] > 0, ≤ T: the controller's sample period"));
  a.Visit(Map("integrator", [&](Archive& b) { Serialize(b, sim.integrator); }));
  a.Visit(Double("divergence_bound", &sim.divergence_bound)
              .Positive("must be > 0")
              .EmitIf(sim.divergence_bound != 1e8)
              .Doc("run-health guard: a plant state (any unit) beyond this in magnitude ends the run as "
                   "`diverged` (summary `run_status`, exit 6, docs/robustness.md); NaN or inf in a step always does"));
}

namespace {
/// initial_value / final_value: a map output → number.
Key OutputValues(const char* name, std::map<std::string, double>* field, const std::vector<std::string>& outputs,
                 const char* meaning) {
  return Custom(
             name,
             [field, outputs](const Node& values) {
               if (!values.defined()) return;
               if (!values.is_map()) values.FailGot("must be a map output -> number");
               for (const auto& key : values.keys()) {
                 const Node v = values[key];
                 if (std::find(outputs.begin(), outputs.end(), key) == outputs.end())
                   v.Fail("unknown output" + Suggest(key, outputs));
                 (*field)[key] = v.AsFinite();
               }
             },
             [field](YAML::Emitter& e) {
               e << YAML::BeginMap;
               for (const auto& [k, v] : *field) e << YAML::Key << YamlText{k} << YAML::Value << YamlNum(v);
               e << YAML::EndMap;
             })
      .EmitIf(!field->empty())
      .Doc(meaning);
}
}  // namespace

void Serialize(Archive& a, OutputSpec& out, const std::vector<std::string>& outputs) {
  a.Visit(Double("settling_band", &out.settling_band)
              .Check([](const double& v) { return v > 0 && v < 1; }, "must be between 0 and 1")
              .Doc("settling band, fraction of the step"));
  a.Visit(Custom(
              "rise_limits",
              [&out](const Node& rise) {
                if (!rise.defined()) return;
                const auto v = rise.AsDoubleList();
                if (v.size() != 2 || !(v[0] >= 0 && v[0] < v[1] && v[1] <= 1))
                  rise.FailGot("must be [low, high] with 0 <= low < high <= 1");
                out.rise_low = v[0];
                out.rise_high = v[1];
              },
              [&out](YAML::Emitter& e) {
                e << YAML::Flow << YAML::BeginSeq << YamlNum(out.rise_low) << YamlNum(out.rise_high) << YAML::EndSeq;
              })
              .Doc("`[low, high]` fractions for the rise time")
              .DefaultText(fmt::format("`[{}, {}]`", Num(out.rise_low), Num(out.rise_high))));
  a.Visit(Int("dense_subdivisions", &out.dense_subdivisions)
              .Check([](const int& v) { return v >= 1 && v <= 1000; },
                     "must be between 1 and 1000 (1: controller samples only)")
              .Doc("dense output: each sample interval is split into this many equal parts (1–1000) at which the "
                   "plant is recorded from CVODE's interpolating polynomial (no stop, no re-initialisation: the "
                   "steps and the sample states are those of a run without dense output); the time-domain indices "
                   "use that record (1: the samples only)"));
  a.Visit(
      OutputValues("initial_value", &out.initial_value, outputs, "map output → explicit y_init of the step indices"));
  a.Visit(OutputValues("final_value", &out.final_value, outputs, "map output → explicit y_final of the step indices"));
}

Key DisturbancesKey(Scenario& s, std::vector<std::string>* names) {
  return ListOfMaps<DisturbanceSpec>("disturbances", &s.disturbances,
                                     [&s, names](Archive& a, DisturbanceSpec& d) { Serialize(a, d, s, names); })
      .Doc("list of disturbance inputs, each a map of the keys below")
      .DefaultText("none");
}

void Serialize(Archive& a, DisturbanceSpec& d, const Scenario& s, std::vector<std::string>* names) {
  const bool state_space = s.plant.model.kind == ModelSpec::Kind::kStateSpace;
  a.Visit(String("name", &d.name)
              .Required()
              .Check([names](const Node& n, const std::string& name) {
                if (!detail::IsIdentifier(name)) n.FailGot("must be an identifier (letters, digits, _)");
                if (names == nullptr) return;
                if (std::find(names->begin(), names->end(), name) != names->end())
                  n.FailGot("names must be unique across inputs, outputs and disturbances");
                names->push_back(name);
              })
              .Doc("the disturbance signal's name (an identifier, unique across inputs, outputs and disturbances)")
              .DefaultText("(required)"));
  a.Visit(String("unit", &d.unit).Required().Doc("its unit").DefaultText("(required)"));
  // Where it enters: an output (through the filter), an input, or a state's derivative; exactly
  // one, checked on the item's map before any of the three is read.
  const Node item = a.node();
  auto exactly_one = [item](const Node&) {
    if (item["output"].defined() + item["input"].defined() + item["state"].defined() != 1)
      item.Fail("needs exactly one of 'output', 'input' or 'state' (where the disturbance enters)");
  };
  a.Visit(String("output", &d.output)
              .Before(exactly_one)
              .Check(NameIn(detail::Names(s.plant.outputs), "output"))
              .EmitIf(!d.output.empty())
              .Doc("the output it enters: the filter's output adds to y; exactly one of `output`, `input` and "
                   "`state`")
              .DefaultText(""));
  a.Visit(String("input", &d.input)
              .Check(NameIn(detail::Names(s.plant.inputs), "input"))
              .Check([&s](const Node& n, const std::string& input) {
                // A fanned-out input (a transfer matrix whose column has several dead times) reaches its
                // elements at different times; an entry through B[:, i] would not.
                const auto& ch = s.plant.model.channels;
                if (!ch) return;
                const auto& ins = s.plant.inputs;
                const auto i =
                    std::find_if(ins.begin(), ins.end(), [&](const SignalInfo& x) { return x.name == input; }) -
                    ins.begin();
                if (std::count(ch->input_sources.begin(), ch->input_sources.end(), i) > 1)
                  n.Fail("input " + input +
                         " reaches the outputs through several dead times (its column of the transfer matrix), "
                         "which a disturbance entering it would not: enter it at an output");
              })
              .EmitIf(!d.input.empty())
              .Doc("or the input it enters: the filter's output f adds to that input as applied to the plant "
                   "(after the actuator model, not limited by it): ẋ += B[:, i] f, y += D[:, i] f; e.g. an aileron "
                   "bias or a surface misrigging. Not an input that fans out into several dead times (a transfer "
                   "matrix column)")
              .DefaultText(""));
  a.Visit(String("state", &d.state)
              .Check([state_space](const Node& n, const std::string&) {
                if (!state_space)
                  n.Fail("needs a state_space plant (named states); for a transfer function use input or output");
              })
              .Check(NameIn(detail::Names(s.plant.states), "state"))
              .EmitIf(!d.state.empty())
              .Doc("or the state whose derivative it enters (`state_space` plants): ẋ_j += f; e.g. a rolling "
                   "moment into ṗ [rad/s²]")
              .DefaultText(""));
  a.Visit(Custom(
              "filter",
              [&d](const Node& filter) {
                if (!filter.defined()) return;
                d.has_filter = true;
                d.filter = detail::ParseModelSpec(filter, "a disturbance filter");
                if (detail::ModelInputs(d.filter) != 1 || detail::ModelOutputs(d.filter) != 1)
                  filter.Fail("must have one input and one output");
                try {
                  if (d.filter.kind == ModelSpec::Kind::kStateSpace)
                    models::ContinuousLti(d.filter.A, d.filter.B, d.filter.C, d.filter.D);
                } catch (const InvalidArgument& e) {
                  filter.Fail(e.what());
                }
              },
              [&d](YAML::Emitter& e) {
                e << YAML::BeginMap;
                detail::EmitModel(e, d.filter);
                e << YAML::EndMap;
              })
              .EmitIf(d.has_filter)
              .Doc("its model: `transfer_function` or `state_space`, one input and one output (the paper's Y_d(s) "
                   "= 0.1/(0.01 s + 1))")
              .DefaultText("static gain 1"));
  a.Visit(Bool("measured", &d.measured).Doc("fed forward to the controller (legacy \"measured disturbance\")"));
  a.Visit(Custom(
              "signal",
              [&d](const Node& n) {
                if (!n.defined()) n.Fail("is required but missing");
                d.signal = ParseSignal(n);  // schema_signals.cpp
              },
              [&d](YAML::Emitter& e) { EmitSignal(e, d.signal); })
              .Doc("its time signal (required), see Signals")
              .DefaultText("(required)"));
}

void Serialize(Archive& a, AnalysisSpec& an, const std::vector<SignalInfo>& states) {
  std::vector<std::string> names;
  for (const auto& x : states) names.push_back(x.name);
  a.Visit(Map("flying_qualities", [&](Archive& fq) {
            fq.Visit(String("category", &an.category)
                         .OneOf({"A", "B", "C"}, "must be A, B or C (MIL-F-8785C flight-phase category)")
                         .Doc("MIL-F-8785C flight-phase category `A` (rapid manoeuvring), `B` (cruise, climb, "
                              "loiter), `C` (take-off, approach, landing); Class I"));
            fq.Visit(Map("states",
                         [&](Archive& st) {
                           for (const char* role : {"v", "p", "r", "phi"}) {
                             const std::string r = role;
                             st.Visit(
                                 String(role, &an.lateral_states[role])
                                     .Required()
                                     .Check([names, states, r](const Node& v, const std::string& name) {
                                       const auto it = std::find(names.begin(), names.end(), name);
                                       if (it == names.end())
                                         v.Fail("unknown plant state '" + name + "'" + Suggest(name, names));
                                       const auto& unit = states[static_cast<std::size_t>(it - names.begin())].unit;
                                       if (r == "phi" && unit != "rad" && unit != "deg")
                                         v.Fail("the bank-angle state needs the unit rad or deg (got '" + unit + "')");
                                     }));
                           }
                         })
                         .Required()
                         .EmitSorted()
                         .Doc("map of the lateral roles `v`, `p`, `r`, `phi` (all four) to plant state names "
                              "(`plant.states`); `phi`'s unit must be `rad` or `deg`")
                         .DefaultText("(required)"));
          }).Optional(&an.flying_qualities));
}

}  // namespace uavmpc::scenario::schema
