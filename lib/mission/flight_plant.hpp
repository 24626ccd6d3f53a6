#pragma once
/// The flight-path mission plant (issue 11, item 1): the scenario's lateral LTI model coupled with
/// the nonlinear horizontal kinematics of a coordinated turn, integrated as one ODE.
///
/// States x = [x_lat (n_lat); n; e; ψ] (n_lat + 3), inputs w = [u (nu); d (nd)] as the lateral model's:
///   ẋ_lat = A x_lat + B w                                   the lateral model (paper eq. 48 with
///                                                           inputs δa, δr, or the roll model of
///                                                           eqs. 49–51), its disturbance filters
///                                                           and turbulence states included
///   φ     = s_φ · (c_φᵀ x_lat + d_φᵀ w)                     the bank [rad]: a state (c_φ a unit row)
///                                                           or an output row of (C, D); s_φ = 1 for
///                                                           rad, π/180 for deg
///   ψ̇     = (g/V) tan φ                                     coordinated turn (Beard & McLain 2012,
///   ṅ     = V cos ψ + w_N                                   ch. 9; the wind triangle of ch. 2),
///   ė     = V sin ψ + w_E                                   exact for |φ| < 90°: no small angles
///   y     = C x_lat + D w                                   (ny, the lateral model's outputs)
/// V: airspeed [m/s] (constant), (w_N, w_E): the mean wind [m/s] (where the air moves to);
/// turbulence keeps entering through the lateral model's disturbance inputs.
///
/// Analytic Jacobian, with σ = (g/V) s_φ / cos² φ:
///   ∂ẋ_lat/∂x_lat = A, ∂ẋ_lat/∂w = B; ∂ψ̇/∂x_lat = σ c_φᵀ, ∂ψ̇/∂w = σ d_φᵀ;
///   ∂ṅ/∂ψ = −V sin ψ, ∂ė/∂ψ = V cos ψ (all other entries 0).
/// Recorded (trace columns): north, east [m], heading ψ [rad] (unwrapped, as integrated), course
/// χ = atan2(ė, ṅ) [rad] ∈ (−π, π].
#include <string>
#include <vector>

#include "core/types.hpp"
#include "models/continuous_lti.hpp"
#include "sim/plant.hpp"

namespace uavmpc::mission {

inline constexpr double kGravity = 9.80665;  ///< [m/s²], the guidance layer's standard gravity

/// Where the bank angle φ comes from: a state of the lateral model or one of its outputs.
struct BankSource {
  enum class Kind { kState, kOutput };
  Kind kind = Kind::kState;
  Index index = 0;     ///< state or output index in the lateral model
  double scale = 1.0;  ///< to radians: 1 (rad) or π/180 (deg)
};

struct FlightParameters {
  double airspeed = 19.0;   ///< V [m/s] > 0
  double wind_north = 0.0;  ///< w_N [m/s]
  double wind_east = 0.0;   ///< w_E [m/s]
  double gravity = kGravity;
};

class FlightPlant : public sim::Plant {
 public:
  /// lateral: inputs [u (num_control_inputs); d], states including any disturbance filters.
  /// Throws InvalidArgument for V ≤ 0, a bank index out of range or a non-finite wind.
  FlightPlant(models::ContinuousLti lateral, Index num_control_inputs, BankSource bank,
              const FlightParameters& parameters);

  Index num_states() const override { return nl_ + 3; }
  Index num_control_inputs() const override { return nu_; }
  Index num_disturbance_inputs() const override { return lateral_.num_inputs() - nu_; }
  Index num_outputs() const override { return lateral_.num_outputs(); }

  void Derivative(double t, const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& w,
                  Eigen::Ref<Vector> xdot) const override;
  void Output(double t, const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& w,
              Eigen::Ref<Vector> y) const override;
  bool has_jacobian() const override { return true; }
  void Jacobian(double t, const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& w, Eigen::Ref<Matrix> dfdx,
                Eigen::Ref<Matrix> dfdw) const override;

  /// Integrator method `zoh`: the lateral states exact (x_lat(t + s) = Φ(s) x_lat + Γ(s) w,
  /// models::ZohCache), n, e, ψ by classical RK4 (Butcher 2008, §2.3) on sub-steps s ≤ max_step
  /// (0: kDefaultZohStep) of each interval, its stages fed the exact bank φ(t0), φ(t0 + s/2),
  /// φ(t0 + s) — so ψ is Simpson's rule on (g/V) tan φ and the global error is O(s⁴)
  /// (docs/simulator.md, "Exact propagation", for the measured accuracy).
  std::unique_ptr<sim::StepPropagator> MakeStepPropagator(double max_step) const override;
  static constexpr double kDefaultZohStep = 0.005;  ///< [s]

  std::vector<std::string> recorded_names() const override { return {"north", "east", "heading", "course"}; }
  void Record(double t, const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& w,
              Eigen::Ref<Vector> out) const override;

  /// φ [rad] at (x, w).
  double Bank(const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& w) const;
  /// Index of north in x (east, heading follow).
  Index north_index() const { return nl_; }
  const models::ContinuousLti& lateral_model() const { return lateral_; }
  const FlightParameters& parameters() const { return parameters_; }

 private:
  models::ContinuousLti lateral_;
  Index nl_, nu_;
  BankSource bank_;
  FlightParameters parameters_;
  Vector bank_row_x_, bank_row_w_;  ///< s_φ c_φ (n_lat), s_φ d_φ (nu + nd)
};

}  // namespace uavmpc::mission
