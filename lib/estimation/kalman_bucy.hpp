#pragma once
/// The continuous-time Kalman–Bucy observer (the paper's observer eq. 47 read in continuous time
/// with the noise intensities of eq. 20; Octave's and MATLAB's `lqe`), run in the sampled loop:
///   dx̂/dt = A x̂ + B u + L (y − C x̂ − D u),   L = P Cᵀ V⁻¹,
///   A P + P Aᵀ − P Cᵀ V⁻¹ C P + W = 0   (the filter CARE; SLICOT SB02MD as the dual control CARE)
/// W (n×n) the process-noise intensity [state unit²/s], V (p×p) > 0 the measurement-noise intensity
/// [output unit²·s]. Sizes: n states, m inputs, p measured outputs, q plant outputs.
///
/// Sampled use. The simulator holds u over [t_k, t_{k+1}); the observer holds the measurement the
/// same way: over [t_k, t_{k+1}] it sees u_k and ȳ_k = y_k − D u_{k−1} (the part C x(t_k) + noise of
/// the sample: y(t_k) saw the input held before t_k), so the innovation is ȳ_k − C x̂(t), and the
/// observer is integrated exactly:
///   x̂(t_{k+1}) = Φ_o x̂(t_k) + Γ_u u_k + Γ_y ȳ_k,   [Φ_o Γ_u Γ_y; 0 I] = exp([A − LC  B  L; 0 0 0] Δt)
/// Update(y_k, u_{k−1}) advances x̂(t_{k−1}) → x̂(t_k) with u_{k−1} and the stored ȳ_{k−1}, then stores
/// ȳ_k: x̂(t_k) has seen the samples up to t_{k−1} (the newest acts from t_k on, as a continuous
/// observer fed a held measurement does). x̂(t_0) is the initial estimate.
///
/// Optional output-disturbance states (offset-free estimation), as the discrete filter's but
/// continuous: ḋ = w_d with intensity W_d (p×p), y = C x + d + D u + v.
#include <vector>

#include "core/types.hpp"
#include "estimation/state_estimator.hpp"
#include "models/continuous_lti.hpp"

namespace uavmpc::estimation {

struct KalmanBucySettings {
  models::ContinuousLti model;  ///< A, B, C (p×n, the measured rows), D (p×m)
  Matrix process_noise;         ///< W (n×n), intensity
  Matrix measurement_noise;     ///< V (p×p) > 0, intensity
  double sample_period = 0.0;   ///< Δt > 0 of the loop
  bool output_disturbance = false;
  Matrix disturbance_noise;   ///< W_d (p×p), intensity, with output_disturbance
  Vector initial_estimate;    ///< x̂(t_0) (n, or n + p with disturbance states; empty: 0)
  std::vector<int> measured;  ///< indices of the measured outputs in the y passed to Update
};

class KalmanBucyObserver final : public StateEstimator {
 public:
  /// Design work: the CARE (NumericalError if (A, C) is not detectable or it has no stabilising
  /// solution) and the exact discretisation of the observer.
  explicit KalmanBucyObserver(KalmanBucySettings settings);

  void Reset() override;
  const Vector& Update(const Eigen::Ref<const Vector>& y, const Eigen::Ref<const Vector>& u_prev) override;
  /// From another Kalman–Bucy observer of the same plant states: x̂(t_k) and the held measurement of
  /// every output both measure (for an output `from` did not measure, the prediction C x̂).
  void TakeOver(const StateEstimator& from) override;
  Index num_states() const override { return n_; }
  const Vector& estimate() const override { return xhat_out_; }
  /// η_k = [x̂_o(t_k); ȳ_k] (n (+ p) + p): G1 = [Φ_o Γ_y; 0 0], G2 = [Γ_u; −D], G3 = [0; S_m].
  LinearEstimatorModel SteadyStateModel(Index num_outputs) const override;

  const Matrix& gain() const { return L_; }        ///< L (n(+p)×p)
  const Matrix& covariance() const { return P_; }  ///< P, the CARE's solution (n(+p)×n(+p))
  double care_residual() const { return residual_; }
  const Matrix& A() const { return A_; }  ///< the observer's model (with the disturbance states)
  const Matrix& C() const { return C_; }
  const Matrix& Phi() const { return Phi_o_; }  ///< e^{(A − LC)Δt}
  const KalmanBucySettings& settings() const { return s_; }

 private:
  KalmanBucySettings s_;
  Index n_ = 0;
  Matrix A_, C_, D_, L_, P_, Phi_o_, Gamma_u_, Gamma_y_;
  Vector x0_, xhat_, xnext_, xhat_out_, ybar_;
  double residual_ = 0.0;
  bool first_ = true;
};

}  // namespace uavmpc::estimation
