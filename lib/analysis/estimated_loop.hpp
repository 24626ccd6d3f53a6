#pragma once
/// The linear controller seen by the plant when a full-state controller feeds back the estimate
/// of a steady-state Kalman filter (the scenario's `estimator:`), for `uavmpc analyze`.
///
/// The estimator as a linear system (estimation/state_estimator.hpp, its state η of size n_f):
///   η_k = G1 η_{k−1} + G2 u(k−1) + G3 y(k),  x̂ = E η (the first n entries);
/// for the Kalman filter G1 = (I − MC)Φ, G2 = (I − MC)Γ − M D, G3 = M S_m (S_m picks the measured
/// outputs from y, η = x̂_f(k|k)); for the Kalman–Bucy observer η = [x̂_o(t_k); ȳ_k] (kalman_bucy.hpp).
/// Below η stands for η_{k−1}. With the controller
/// ξ⁺ = A ξ + B_x x̂ + B_r r, u = C ξ + D_x x̂ + D_r r, the composite state is [η; ξ; u(k−1)]:
///   [η; ξ; u_prev]⁺ = [G1 0 G2; B_x E G1  A  B_x E G2; D_x E G1  C  D_x E G2] [η; ξ; u_prev]
///                     + [G3; B_x E G3; D_x E G3] y + [0; B_r; D_r] r
///   u = [D_x E G1  C  D_x E G2] [η; ξ; u_prev] + D_x E G3 y + D_r r
/// an output-feedback controller (feeds_back_state = false). Sizes as in LinearControllerModel.
#include "control/controller.hpp"
#include "estimation/state_estimator.hpp"

namespace uavmpc::analysis {

/// `state_feedback` must have feeds_back_state = true and x of the filter's size n; `num_outputs`
/// is q, the size of the plant's measurement vector y. Uses the estimator's steady-state gain.
control::LinearControllerModel ComposeWithEstimator(const control::LinearControllerModel& state_feedback,
                                                    const estimation::StateEstimator& filter, Index num_outputs);

}  // namespace uavmpc::analysis
