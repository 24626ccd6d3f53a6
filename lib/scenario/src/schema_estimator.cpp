// The schema of the top-level `estimator:` block (a Kalman filter of the plant model's states).
#include <fmt/format.h>

#include "loader_detail.hpp"
#include "schema_blocks.hpp"

namespace uavmpc::scenario {
namespace schema {

void Serialize(Archive& a, EstimatorSpec& est, const Scenario& s) {
  const auto outs = detail::Names(s.plant.outputs);
  a.Visit(String("type", &est.type)
              .Required()
              .OneOf({"kalman", "kalman_bucy"}, "unknown estimator type; available: kalman, kalman_bucy")
              .Doc("`kalman` (the discrete filter on the ZOH model) or `kalman_bucy` (the continuous observer "
                   "dx̂/dt = A x̂ + B u + L (y − C x̂ − D u), L from the filter CARE as Octave's `lqe`, the "
                   "measurement held between samples)"));
  const bool bucy = est.type == "kalman_bucy";
  a.Visit(String("mode", &est.mode)
              .OneOf({"steady_state", "time_varying"}, "must be 'steady_state' or 'time_varying'")
              .Then([&est, bucy](const Node& n) {
                if (bucy && est.mode != "steady_state")
                  n.Fail("a kalman_bucy observer has the steady-state gain; time_varying is for type kalman");
              })
              .Doc("`steady_state` (the gain from the filter DARE, solved by SLICOT as the dual control DARE) or "
                   "`time_varying` (the covariance recursion, Joseph form); `kalman` only"));
  if (a.parsing() && s.plant.model.kind != ModelSpec::Kind::kStateSpace)
    a.node().Fail("the Kalman filter needs a state_space plant (named states)");
  a.Visit(NameList("measured", &est.measured, outs, "output")
              .Unique()
              .Check([](const Node& n, const std::vector<std::string>& v) {
                if (v.empty()) n.Fail("must name at least one output");
              })
              .Then([&est, outs](const Node& n) {
                if (!n.defined()) est.measured = outs;
              })
              .Doc("the plant outputs the filter uses")
              .DefaultText("every output"));
  const Index n = a.parsing() ? s.plant.model.A.rows() : 0, p = static_cast<Index>(est.measured.size());
  a.Visit(SquareMatrix("process_noise", &est.process_noise, n, "process_noise W (n = plant states)")
              .Doc("W (n×n; number, diagonal list or matrix), the **continuous** intensity of white noise on ẋ "
                   "[state unit²/s]; for `kalman` Q_d = ∫_0^Δt e^{Aτ} W e^{Aᵀτ} dτ (Van Loan). This or "
                   "`process_noise_per_sample`")
              .EmitIf(est.process_noise.size() > 0 || est.process_noise_per_sample.size() == 0)
              .DefaultText("(required unless `process_noise_per_sample`)"));
  a.Visit(SquareMatrix("process_noise_per_sample", &est.process_noise_per_sample, n,
                       "process_noise_per_sample Q_d (n = plant states)")
              .Then([&a, bucy](const Node& q) {
                const bool per_sample = q.defined(), intensity = a.node()["process_noise"].defined();
                if (per_sample && bucy) q.Fail("a kalman_bucy observer takes the intensity process_noise W");
                if (per_sample && intensity)
                  q.Fail("give process_noise (W) or process_noise_per_sample (Q_d), not both");
                if (!per_sample && !intensity)
                  a.node().Fail(bucy ? "process_noise (the intensity W) is required"
                                     : "process_noise (the intensity W) or process_noise_per_sample (Q_d) is required");
              })
              .EmitIf(est.process_noise_per_sample.size() > 0)
              .Doc("Q_d (n×n), the covariance of the process noise added to x per **sample** (`kalman`: the "
                   "convention of Octave's `dlqe` with G = I, i.e. G Q Gᵀ; Q_d ≈ W Δt for a short Δt)")
              .DefaultText("(from `process_noise`)"));
  a.Visit(
      SquareMatrix("measurement_noise", &est.measurement_noise, p, "measurement_noise V (one row per measured output)")
          .Required()
          .Check([](const Node& v, const Matrix& V) {
            if (Eigen::LLT<Matrix>(V).info() != Eigen::Success) v.Fail("measurement_noise V must be positive definite");
          })
          .Doc("V (p×p, p = measured outputs), > 0: `kalman` the variance of each **sample** [output unit²]; "
               "`kalman_bucy` the **continuous** intensity [output unit²·s] (a sample variance σ² at Δt is "
               "about σ²Δt)"));
  a.Visit(Bool("output_disturbance", &est.output_disturbance)
              .Doc("p random-walk disturbance states added to the measured outputs (offset-free estimation: a "
                   "constant sensor bias or output offset is absorbed by d̂ instead of corrupting x̂)"));
  a.Visit(PerSignal<double>("disturbance_noise", &est.disturbance_noise, est.measured,
                            [](const Node& x) {
                              const double v = x.AsFinite();
                              if (!(v > 0)) x.FailGot("must be > 0 (variance per sample)");
                              return v;
                            })
              .Initial(1e-6)
              .Before([&est](const Node& dn) {
                if (dn.defined() && !est.output_disturbance) dn.Fail("is only used with output_disturbance: true");
              })
              .EmitIf(est.output_disturbance)
              .Doc("per measured output (with `output_disturbance`): `kalman` the random walk's variance per "
                   "sample, `kalman_bucy` its intensity [output unit²/s]"));
  a.Visit(FixedVector("initial_estimate", &est.initial_estimate, n, "state").Doc("x̂(0|−1) (n)"));
  const Index na = n + (est.output_disturbance ? p : 0);
  a.Visit(SquareMatrix("initial_covariance", &est.initial_covariance, na,
                       "initial_covariance (n = states [+ output disturbances])")
              .Then([bucy](const Node& c) {
                if (bucy && c.defined())
                  c.Fail("is for type kalman (a kalman_bucy observer has no covariance recursion)");
              })
              .Doc("P(0|−1) (n×n, or (n+p)×(n+p) with output disturbances); `kalman` only")
              .DefaultText("the steady-state prior covariance"));
}

}  // namespace schema

namespace detail {
schema::Key EstimatorKey(Scenario& s) {
  return schema::Map("estimator", [&s](schema::Archive& a) { schema::Serialize(a, s.estimator, s); })
      .Optional(&s.estimator.enabled);
}
}  // namespace detail

}  // namespace uavmpc::scenario
