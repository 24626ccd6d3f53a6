// Parsing of the top-level estimator: block.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "loader_detail.hpp"
#include "scenario/build.hpp"
#include "scenario/loader.hpp"

namespace uavmpc::scenario::detail {
namespace {
bool Contains(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}
}  // namespace

void ParseEstimator(const Node& e, Scenario& s, const Node&) {
  auto& est = s.estimator;
  if (!e.defined()) return;
  e.RequireMap();
  e.CheckKeys({"type", "mode", "measured", "process_noise", "measurement_noise", "output_disturbance",
               "disturbance_noise", "initial_estimate", "initial_covariance"});
  est.enabled = true;
  const Node type = e.Required("type");
  est.type = type.AsString();
  if (est.type != "kalman") type.FailGot("unknown estimator type; available: kalman");
  const Node mode = e["mode"];
  if (mode.defined()) {
    est.mode = mode.AsString();
    if (est.mode != "steady_state" && est.mode != "time_varying")
      mode.FailGot("must be 'steady_state' or 'time_varying'");
  }
  if (s.plant.model.kind != ModelSpec::Kind::kStateSpace)
    e.Fail("the Kalman filter needs a state_space plant (named states)");
  const auto outs = Names(s.plant.outputs);
  const Node meas = e["measured"];
  if (meas.defined()) {
    meas.RequireSequence();
    for (std::size_t i = 0; i < meas.size(); ++i) {
      const std::string name = meas.at(i).AsString();
      if (!Contains(outs, name)) meas.at(i).Fail("unknown output '" + name + "'" + SuggestName(name, outs));
      if (Contains(est.measured, name)) meas.at(i).FailGot("is listed twice");
      est.measured.push_back(name);
    }
    if (est.measured.empty()) meas.Fail("must name at least one output");
  } else {
    est.measured = outs;
  }
  const Index n = s.plant.model.A.rows(), p = static_cast<Index>(est.measured.size());
  est.process_noise = ParseSquareMatrix(e.Required("process_noise"), n, "process_noise W (n = plant states)");
  const Node v = e.Required("measurement_noise");
  est.measurement_noise = ParseSquareMatrix(v, p, "measurement_noise V (one row per measured output)");
  if (Eigen::LLT<Matrix>(est.measurement_noise).info() != Eigen::Success)
    v.Fail("measurement_noise V must be positive definite");
  est.output_disturbance = e.Bool("output_disturbance", false);
  for (const auto& o : est.measured) est.disturbance_noise[o] = 1e-6;
  const Node dn = e["disturbance_noise"];
  if (dn.defined() && !est.output_disturbance) dn.Fail("is only used with output_disturbance: true");
  ForEachSignal(dn, est.measured, [&](const std::string& name, const Node& x) {
    est.disturbance_noise[name] = x.AsFinite();
    if (!(est.disturbance_noise[name] > 0)) x.FailGot("must be > 0 (variance per sample)");
  });
  const Node x0 = e["initial_estimate"];
  if (x0.defined()) {
    const auto vals = x0.AsDoubleList();
    if (static_cast<Index>(vals.size()) != n)
      x0.Fail(fmt::format("must have one entry per state ({}, got {})", n, vals.size()));
    est.initial_estimate = Eigen::Map<const Vector>(vals.data(), n);
    if (!est.initial_estimate.allFinite()) x0.FailGot("must be finite");
  } else {
    est.initial_estimate = Vector::Zero(n);
  }
  const Node p0 = e["initial_covariance"];
  const Index na = n + (est.output_disturbance ? p : 0);
  if (p0.defined())
    est.initial_covariance = ParseSquareMatrix(p0, na, "initial_covariance (n = states [+ output disturbances])");
}

}  // namespace uavmpc::scenario::detail
