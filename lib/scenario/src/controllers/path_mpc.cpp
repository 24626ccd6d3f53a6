// The row of `controller.type: path_mpc` (controllers/path_mpc.hpp; the MPC path follower of
// lib/control/path, docs/path-mpc.md): its keys, checks, emission and design.
#include "scenario/controllers/path_mpc.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "control/path/path_mpc_controller.hpp"
#include "controllers/context.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"
#include "loader_detail.hpp"
#include "mission/path_mpc_loop.hpp"
#include "scenario/build.hpp"
#include "scenario/flight_mission.hpp"
#include "schema_blocks.hpp"

namespace uavmpc::scenario {
namespace {
using schema::Archive;
using schema::Node;

/// A state-name key (bank_state, roll_rate_state, sideslip_state).
schema::Key StateName(const char* name, std::string* field, const ControllerContext& c, bool required,
                      std::string meaning) {
  std::vector<std::string> states;
  for (const auto& x : c.s.plant.states) states.push_back(x.name);
  auto k = schema::String(name, field)
               .Check([states](const Node& n, const std::string& v) {
                 if (std::find(states.begin(), states.end(), v) == states.end())
                   n.Fail("unknown plant state '" + v + "'" + schema::Suggest(v, states));
               })
               .Doc(std::move(meaning));
  if (required)
    k.Required();
  else  // not emitted when unset: "" reads back as an unknown state (a finding of the fuzzer)
    k.DefaultText("none").EmitIf(!field->empty());
  return k;
}

/// A list of horizon samples j ∈ [1, Np], increasing.
schema::Key Samples(const char* name, std::vector<int>* field, const PathMpcSpec& m, std::string meaning,
                    std::string default_text) {
  return schema::Custom(
             name,
             [field, &m](const Node& n) {
               if (!n.defined()) return;
               *field = n.AsIntList();
               if (field->empty()) n.Fail("must be a non-empty list of horizon samples");
               for (std::size_t i = 0; i < field->size(); ++i) {
                 const int j = (*field)[i];
                 if (j < 1 || j > m.prediction_horizon)
                   n.at(i).FailGot(fmt::format("horizon samples must lie in [1, Np = {}]", m.prediction_horizon));
                 if (i > 0 && j <= (*field)[i - 1]) n.at(i).FailGot("horizon samples must increase");
               }
             },
             [field](YAML::Emitter& e) {
               e << YAML::Flow << YAML::BeginSeq;
               for (const int j : *field) e << j;
               e << YAML::EndSeq;
             })
      .EmitIf(!field->empty())
      .Doc(std::move(meaning))
      .DefaultText(std::move(default_text));
}

/// What the path follower needs of the plant: a state-space model without dead time.
void CheckPathMpcPlant(const ControllerContext& c) {
  if (c.model.kind != ModelSpec::Kind::kStateSpace)
    c.model_node.Fail(
        fmt::format("the path MPC (type: path_mpc) needs a state-space {} (it feeds back its states)", c.model_word()));
  if (c.model_has_dead_time())
    c.model_node.Fail(fmt::format("the path MPC (type: path_mpc) does not support {} dead time", c.model_word()));
}
}  // namespace

void Serialize(Archive& a, PathMpcSpec& m, const ControllerContext& c) {
  using namespace schema;
  if (a.parsing()) CheckPathMpcPlant(c);
  a.Visit(
      Int("prediction_horizon", &m.prediction_horizon)
          .Check([](const int& v) { return v >= 2 && v <= 5000; }, "the prediction horizon Np must lie in [2, 5000]")
          .Doc("Np [samples]: the horizon (300 at Δt = 0.02 s: 6 s, a little more than a 90° turn at 45° bank)"));
  a.Visit(Custom(
              "control_horizon",
              [&m](const Node& nc) {
                if (!nc.defined()) return;
                if (nc.is_sequence()) {
                  m.move_blocks = nc.AsIntList();
                  m.control_horizon = 0;
                  if (m.move_blocks.empty()) nc.Fail("must be a number Nc or a non-empty list of block lengths");
                  for (std::size_t b = 0; b < m.move_blocks.size(); ++b)
                    if (m.move_blocks[b] < 1) nc.at(b).FailGot("block lengths must be >= 1");
                } else {
                  m.control_horizon = nc.AsInt();
                  m.move_blocks.clear();
                  if (m.control_horizon < 1 || m.control_horizon > m.prediction_horizon)
                    nc.FailGot(fmt::format("the control horizon Nc must lie in [1, Np = {}]", m.prediction_horizon));
                }
              },
              [&m](YAML::Emitter& e) {
                if (m.move_blocks.empty()) return void(e << m.control_horizon);
                e << YAML::Flow << YAML::BeginSeq;
                for (const int b : m.move_blocks) e << b;
                e << YAML::EndSeq;
              })
              .Doc("Nc [samples] (free moves Δu(k) … Δu(k+Nc−1)) or a list of block lengths (the input held inside "
                   "each block; blocks beyond Np dropped, the last one extended or cut to Np)")
              .DefaultText("`[1, 1, 2, 4, 8, 16, 32, 64, 172]`"));
  a.Visit(StateName("bank_state", &m.bank_state, c, true, "the plant state that is the bank angle φ (unit rad)"));
  a.Visit(StateName("roll_rate_state", &m.roll_rate_state, c, false,
                    "the plant state that is the roll rate p (rad/s or deg/s): needed by `max_roll_rate`"));
  a.Visit(StateName("sideslip_state", &m.sideslip_state, c, false,
                    "the plant state that is the sideslip (v or β): a third tracked error, reference 0"));
  a.Visit(Double("cross_track_weight", &m.cross_track_weight)
              .Positive("must be > 0")
              .Doc("q_ey [1/m²] on the cross-track error e_y"));
  a.Visit(Double("heading_weight", &m.heading_weight)
              .AtLeast(0.0, "must be >= 0")
              .Doc("q_eψ [1/rad²] on the heading error e_ψ"));
  a.Visit(Double("sideslip_weight", &m.sideslip_weight)
              .AtLeast(0.0, "must be >= 0")
              .Doc("q_v on the sideslip state (with `sideslip_state`)"));
  a.Visit(PerSignal<double>("move_weight", &m.move_weight, c.ins,
                            [](const Node& v) {
                              const double w = v.AsFinite();
                              if (!(w > 0)) v.FailGot("move weights must be > 0 (they keep the QP strictly convex)");
                              return w;
                            })
              .Initial(1.0)
              .Doc("r > 0 per input [1/unit²] on Σ r Δu²"));
  a.Visit(NamedMaps<PathMpcInputLimits>(
              "constraints", &m.constraints, c.ins,
              [](Archive& b, PathMpcInputLimits& lim, const std::string&) {
                b.Visit(Double("min", &lim.min).AllowInf().Doc("lower surface limit [unit of u] (hard)"));
                b.Visit(Double("max", &lim.max).AllowInf().Doc("upper surface limit [unit of u] (hard)"));
                b.Visit(Double("rate_max", &lim.rate_max)
                            .AllowInf()
                            .Positive("must be > 0")
                            .Doc("|u̇| ≤ rate_max [unit/s] (hard, as |Δu| ≤ rate_max·Δt)"));
              })
              .Unknown("unknown input (path_mpc limits its inputs here and the bank and roll rate by max_bank and "
                       "max_roll_rate)")
              .EveryName()
              .Check([](const Node& v, PathMpcInputLimits& lim, const std::string&) {
                if (lim.min > lim.max)
                  v.Fail(fmt::format("min must not exceed max (got min {} > max {})", lim.min, lim.max));
                if (lim.min == kInf || lim.max == -kInf) v.Fail("min cannot be +inf and max cannot be -inf");
              })
              .DocEntries({{"<input>", "<input>"}})
              .DefaultText("none"));
  a.Visit(Double("max_bank", &m.max_bank)
              .Check([](const double& v) { return v >= 0 && v < 90; }, "the bank limit must lie in [0, 90) deg")
              .Doc("|φ| ≤ φ_max [deg] at the state samples (soft, exact penalty); 0: none. Also the fly-by turn "
                   "radius R_min = V²/(g tan φ_max) of a route's default arcs"));
  a.Visit(Double("max_roll_rate", &m.max_roll_rate)
              .AtLeast(0.0, "the roll-rate limit must be >= 0 deg/s")
              .Then([&m](const Node& n) {
                if (m.max_roll_rate > 0 && m.roll_rate_state.empty())
                  n.Fail("needs roll_rate_state (the plant state that is the roll rate)");
              })
              .Doc("|p| ≤ p_max [deg/s] at the state samples (soft); 0: none"));
  a.Visit(Samples("state_samples", &m.state_samples, m, "horizon samples j ∈ [1, Np] of the bank and roll-rate rows",
                  "1 … 5, every 5th to 50, then every 10th"));
  a.Visit(Samples("keep_out_samples", &m.keep_out_samples, m, "horizon samples j ∈ [1, Np] of the keep-out rows",
                  "every 10th from 5"));
  a.Visit(Double("state_penalty", &m.state_penalty)
              .Positive("must be > 0")
              .Doc("ρ_x: exact penalty of the soft φ, p limits"));
  a.Visit(Double("keep_out_penalty", &m.keep_out_penalty)
              .Positive("must be > 0")
              .Doc("ρ_r [1/m]: exact penalty of the soft keep-out rows"));
  a.Visit(DoubleList("prediction_times", &m.prediction_times)
              .Check([](const Node& n, const std::vector<double>& v) {
                for (std::size_t k = 0; k < v.size(); ++k) {
                  if (!(std::isfinite(v[k]) && v[k] >= 0)) n.at(k).FailGot("prediction times must be >= 0 s");
                  if (k > 0 && v[k] <= v[k - 1]) n.at(k).FailGot("prediction times must increase");
                }
              })
              .EmitIf(!m.prediction_times.empty())
              .Doc("times [s] at whose nearest samples the predicted path (at the keep-out samples) is written to "
                   "the geometry sidecar, for `uavmpc plot --top-view`; needs keep-out regions")
              .DefaultText("none"));
  a.Visit(Map("qp", [&](Archive& b) { Serialize(b, m.qp); }).Then([&m](const Node& n) {
    if (m.qp.fallback != control::QpFallback::kHold)
      n["fallback"].FailGot("the path MPC's fallback is 'hold' (no move) only");
  }));
}

BuiltController BuildController(const PathMpcSpec& m, const Scenario& s) {
  const auto& fm = s.flight_mission;
  if (!fm.enabled) throw InvalidArgument("the path MPC (type: path_mpc) needs a mission: block");
  const auto lateral = ToLti(DesignModel(s)).model;
  const Index nu = static_cast<Index>(s.plant.inputs.size());
  control::PathMpcSettings p;
  p.sample_period = s.simulation.sample_time;
  p.airspeed = fm.airspeed;
  p.gravity = mission::kGravity;
  p.bank_state = detail::SignalIndex(s.plant.states, m.bank_state);
  p.roll_rate_state = m.roll_rate_state.empty() ? -1 : detail::SignalIndex(s.plant.states, m.roll_rate_state);
  p.sideslip_state = m.sideslip_state.empty() ? -1 : detail::SignalIndex(s.plant.states, m.sideslip_state);
  p.design.prediction_horizon = m.prediction_horizon;
  if (m.move_blocks.empty())
    p.design.control_horizon = m.control_horizon;
  else
    p.design.move_blocks = m.move_blocks;
  p.cross_track_weight = m.cross_track_weight;
  p.heading_weight = m.heading_weight;
  p.sideslip_weight = m.sideslip_weight;
  p.input_move_weight.resize(nu);
  p.u_min.resize(nu);
  p.u_max.resize(nu);
  p.rate_max.resize(nu);
  for (Index i = 0; i < nu; ++i) {
    const std::string& name = s.plant.inputs[static_cast<std::size_t>(i)].name;
    p.input_move_weight(i) = m.move_weight.at(name);
    const auto& lim = m.constraints.at(name);
    p.u_min(i) = lim.min;
    p.u_max(i) = lim.max;
    p.rate_max(i) = lim.rate_max;
  }
  p.max_bank = m.max_bank * kDeg;
  if (m.max_roll_rate > 0) {
    const auto& unit = s.plant.states[static_cast<std::size_t>(p.roll_rate_state)].unit;
    p.max_roll_rate = unit == "deg/s" ? m.max_roll_rate : m.max_roll_rate * kDeg;
  }
  p.state_samples = m.state_samples;
  p.keep_out_samples = m.keep_out_samples;
  p.state_penalty = m.state_penalty;
  p.keep_out_penalty = m.keep_out_penalty;
  for (const auto& r : BuildObstacles(s)) p.regions.push_back(r.region);
  for (const auto& i : fm.intruders)  // the margin folded into the protected-zone radius
    p.intruders.push_back(IntruderOf(i, i.margin));
  p.qp.max_iterations = m.qp.max_iterations;
  p.qp.primal_tolerance = m.qp.tolerance;
  p.initial_input = s.plant.initial_input;
  p.num_outputs = static_cast<int>(s.plant.outputs.size());

  const guidance::Path path = BuildFlightPath(s);
  auto buffer = std::make_shared<mission::PathStateBuffer>();
  auto inner = std::make_unique<control::PathMpcController>(lateral, path, p);
  // The mission plant's state: [x_model; disturbance-filter states; n; e; ψ] (BuildPlant, FlightPlant).
  const Index north = BuildPlant(s).model.num_states();
  BuiltController built;
  built.hooks.push_back(std::make_shared<mission::PlantStateTap>(buffer, lateral.num_states(), north, path));
  built.controller = std::make_unique<mission::PathMpcLoopController>(std::move(inner), buffer, m.prediction_times);
  return built;
}

const SignalLimitsMap* EnforcedLimits(const PathMpcSpec&) { return nullptr; }
control::QpFallback FallbackPolicy(const PathMpcSpec&) { return control::QpFallback::kHold; }

std::vector<std::string> DesignSummary(const PathMpcSpec&, const control::Controller& controller) {
  const auto* loop = dynamic_cast<const mission::PathMpcLoopController*>(&controller);
  if (!loop) return {};
  const auto& c = loop->path_mpc();
  std::vector<std::string> lines;
  std::string kappas;
  for (int d = 0; d < c.num_designs(); ++d) kappas += fmt::format("{}{:.6g}", d ? ", " : "", c.design_curvature(d));
  lines.push_back(
      fmt::format("path MPC: {} design(s), one per path curvature |kappa| = [{}] 1/m", c.num_designs(), kappas));
  lines.push_back(fmt::format("QP: {} variables, {} constraint rows, keep-out rows at {} horizon samples",
                              c.num_variables(), c.num_constraint_rows(), c.keep_out_samples().size()));
  return lines;
}

}  // namespace uavmpc::scenario
