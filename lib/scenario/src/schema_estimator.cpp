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
              .OneOf({"kalman"}, "unknown estimator type; available: kalman")
              .Doc("`kalman`"));
  a.Visit(String("mode", &est.mode)
              .OneOf({"steady_state", "time_varying"}, "must be 'steady_state' or 'time_varying'")
              .Doc("`steady_state` (the gain from the filter DARE, solved by SLICOT as the dual control DARE) or "
                   "`time_varying` (the covariance recursion, Joseph form)"));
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
              .Required()
              .Doc("W (n×n; number, diagonal list or matrix), the **continuous** intensity of white noise on ẋ "
                   "[state unit²/s]; Q_d = ∫_0^Δt e^{Aτ} W e^{Aᵀτ} dτ (Van Loan)"));
  a.Visit(
      SquareMatrix("measurement_noise", &est.measurement_noise, p, "measurement_noise V (one row per measured output)")
          .Required()
          .Check([](const Node& v, const Matrix& V) {
            if (Eigen::LLT<Matrix>(V).info() != Eigen::Success) v.Fail("measurement_noise V must be positive definite");
          })
          .Doc("V (p×p, p = measured outputs), > 0: the variance of each **sample** [output unit²]"));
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
              .Doc("variance per sample of the random walk, per measured output (with `output_disturbance`)"));
  a.Visit(FixedVector("initial_estimate", &est.initial_estimate, n, "state").Doc("x̂(0|−1) (n)"));
  const Index na = n + (est.output_disturbance ? p : 0);
  a.Visit(SquareMatrix("initial_covariance", &est.initial_covariance, na,
                       "initial_covariance (n = states [+ output disturbances])")
              .Doc("P(0|−1) (n×n, or (n+p)×(n+p) with output disturbances)")
              .DefaultText("the steady-state prior covariance"));
}

}  // namespace schema

namespace detail {
namespace {
schema::Key EstimatorBlock(Scenario& s) {
  return schema::Map("estimator", [&s](schema::Archive& a) { schema::Serialize(a, s.estimator, s); })
      .Optional(&s.estimator.enabled);
}
}  // namespace

void ParseEstimator(const Node& e, Scenario& s, const Node&) { EstimatorBlock(s).parse(e); }

void EmitEstimator(YAML::Emitter& e, const Scenario& s) {
  auto& spec = const_cast<Scenario&>(s);  // the archives visit mutable fields; emitting only reads them
  schema::EmitArchive::EmitKeys(e, [&](schema::Archive& a) { a.Visit(EstimatorBlock(spec)); });
}
}  // namespace detail

}  // namespace uavmpc::scenario
