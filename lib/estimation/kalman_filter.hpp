#pragma once
/// Discrete Kalman filter for the ZOH-discretised plant (the sampled counterpart of the paper's
/// observer eq. 47 with the noise intensities of eq. 20):
///   x_{k+1} = Φ x_k + Γ u_k + w_k,   y_k = C x_k + D u_{k−1} + v_k,   E w wᵀ = Q_d, E v vᵀ = R_d
/// (the measurement convention of the simulator: y(t_k) sees the input held before t_k).
/// Sizes: n states, m inputs, p measured outputs.
///
/// Each sample, Update(y_k, u_{k−1}):
///   prediction   x̂(k|k−1) = Φ x̂(k−1|k−1) + Γ u_{k−1},   P(k|k−1) = Φ P(k−1|k−1) Φᵀ + Q_d   (k ≥ 1)
///   correction   M_k = P(k|k−1) Cᵀ (C P(k|k−1) Cᵀ + R_d)⁻¹
///                x̂(k|k) = x̂(k|k−1) + M_k (y_k − C x̂(k|k−1) − D u_{k−1})
///                P(k|k) = (I − M_k C) P(k|k−1) (I − M_k C)ᵀ + M_k R_d M_kᵀ   (Joseph form)
/// Steady state: P(k|k−1) → X, the stabilising solution of the filter DARE
///   X = Φ X Φᵀ − Φ X Cᵀ (C X Cᵀ + R_d)⁻¹ C X Φᵀ + Q_d,
/// solved as the dual control DARE SolveDare(Φᵀ, Cᵀ, Q_d, R_d); M = X Cᵀ (C X Cᵀ + R_d)⁻¹ is constant.
///
/// Optional output-disturbance model (offset-free estimation): p extra random-walk states d,
///   d_{k+1} = d_k + w_d,  y_k = C x_k + d_k + D u_{k−1} + v_k,  E w_d w_dᵀ = Q_dist (p×p),
/// i.e. Φ ← blockdiag(Φ, I), Γ ← [Γ; 0], C ← [C I], Q_d ← blockdiag(Q_d, Q_dist).
#include <vector>

#include "core/types.hpp"
#include "estimation/state_estimator.hpp"
#include "models/discretize.hpp"

namespace uavmpc::estimation {

/// Q_d = ∫_0^Δt e^{Aτ} W e^{Aᵀτ} dτ for a continuous white process noise of intensity W (n×n),
/// by Van Loan's method (1978): exp([−A W; 0 Aᵀ]Δt) = [· M12; 0 M22], Q_d = M22ᵀ M12.
Matrix DiscretiseProcessNoise(const Matrix& A, const Matrix& W, double dt);

struct KalmanSettings {
  models::DiscreteLti model;  ///< Φ, Γ, C (p×n, the measured rows), D (p×m)
  Matrix process_noise;       ///< Q_d (n×n), per sample
  Matrix measurement_noise;   ///< R_d (p×p) > 0, per sample
  bool time_varying = false;  ///< covariance recursion; else the steady-state gain
  bool output_disturbance = false;
  Matrix disturbance_noise;   ///< Q_dist (p×p), with output_disturbance
  Vector initial_estimate;    ///< x̂(0|−1) (n, or n + p with disturbance states; empty: 0)
  Matrix initial_covariance;  ///< P(0|−1) (empty: the steady-state X)
  std::vector<int> measured;  ///< indices of the measured outputs in the measurement vector passed to Update
};

class KalmanFilter final : public StateEstimator {
 public:
  /// Design work: the DARE (always: X is the default P(0|−1) and the reported steady state).
  /// Throws NumericalError if (Φ, C) is not detectable or the DARE has no stabilising solution.
  explicit KalmanFilter(KalmanSettings settings);

  /// Resets to x̂(0|−1), P(0|−1).
  void Reset() override;
  /// The step above; y holds every plant output (the measured ones are picked by `measured`).
  /// Returns x̂(k|k) of the plant states (n; without the disturbance states). Allocation-free.
  const Vector& Update(const Eigen::Ref<const Vector>& y, const Eigen::Ref<const Vector>& u_prev) override;
  /// Continues where `from` stands (a filter on the same plant model, possibly another measured set:
  /// the reconfiguration after a sensor fault, sim/fault.hpp): x̂(k−1|k−1) and P(k−1|k−1) are copied,
  /// the plant states one to one and each output-disturbance state from `from`'s state of the same
  /// output (0, with the steady posterior variance, for an output `from` did not measure).
  void TakeOver(const StateEstimator& from) override;
  /// G1 = (I − MC)Φ, G2 = (I − MC)Γ − M D, G3 = M S_m (S_m picks the measured outputs), η = x̂_f(k|k).
  LinearEstimatorModel SteadyStateModel(Index num_outputs) const override;

  Index num_states() const override { return n_; }         ///< n (plant states)
  Index num_filter_states() const { return Phi_.rows(); }  ///< n (+ p)
  const Vector& estimate() const override { return xhat_out_; }
  const Vector& full_estimate() const { return xpost_; }                ///< [x̂; d̂](k|k)
  const Matrix& steady_prior_covariance() const { return X_; }          ///< X (filter DARE)
  const Matrix& steady_posterior_covariance() const { return Xpost_; }  ///< (I − M C) X
  const Matrix& steady_gain() const { return M_ss_; }                   ///< M (n(+p)×p)
  const Matrix& gain() const { return M_; }                             ///< M_k of the last update
  const Matrix& posterior_covariance() const { return Ppost_; }         ///< P(k|k) (time-varying)
  double dare_residual() const { return residual_; }
  const Matrix& Phi() const { return Phi_; }
  const Matrix& Gamma() const { return Gamma_; }
  const Matrix& C() const { return C_; }
  const Matrix& process_noise() const { return Qd_; }
  const KalmanSettings& settings() const { return s_; }

 private:
  KalmanSettings s_;
  Index n_ = 0;
  Matrix Phi_, Gamma_, C_, D_, Qd_, Rd_, X_, Xpost_, M_ss_, M_, Pprior_, Ppost_, S_, T1_, T2_, IKC_, MT_;
  Vector x0_, xprior_, xpost_, xhat_out_, ym_, innov_;
  Eigen::LLT<Matrix> llt_;
  double residual_ = 0.0;
  bool first_ = true;
};

}  // namespace uavmpc::estimation
