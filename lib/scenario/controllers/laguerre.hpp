#pragma once
/// `controller.type: laguerre`: continuous-time Laguerre MPC (Wang 2009 ch. 6–8; the paper's
/// section 6; lib/control/laguerre). Keys, units and defaults: docs/scenario-reference.md.
#include <map>
#include <string>
#include <vector>

#include "scenario/controllers/controller_row.hpp"

namespace uavmpc::scenario {

struct LaguerreSpec {
  static constexpr const char* kType = "laguerre";
  std::map<std::string, double> pole;           ///< p_k > 0 [1/s] per input
  std::map<std::string, int> terms;             ///< N_k ≥ 1 per input
  double horizon = 0.0;                         ///< Tp [s]
  std::map<std::string, double> output_weight;  ///< Q_y per output (Q = Cᵀ diag(Q_y) C)
  Matrix state_weight;                          ///< full Q (n×n), overrides output_weight when given
  std::map<std::string, double> rate_weight;    ///< r_k > 0 per input
  double alpha = 0.0, beta = 0.0;
  std::string exponential_weighting = "stable";  ///< stable (Q + 2αP∞) | plain (Q) when α > 0 and β = 0
  SignalLimitsMap constraints;     ///< inputs: min, max (u) and rate_min, rate_max (u̇); outputs: min, max
  std::vector<double> lead_times;  ///< [s]
  SoftLimitsSpec soft;
  std::string solver = "active_set";  ///< active_set | hildreth
  QpSpec qp;
  int hildreth_max_sweeps = 38;
  double hildreth_tolerance = 1e-7;
  std::string state = "measured";           ///< measured | observer
  Matrix process_noise, measurement_noise;  ///< W (n×n), V (q×q)
  std::string discretisation = "exact";     ///< exact | euler
  int quadrature_intervals = 0;
};

void Serialize(schema::Archive& a, LaguerreSpec& spec, const ControllerContext& c);
BuiltController BuildController(const LaguerreSpec& spec, const Scenario& s);
const SignalLimitsMap* EnforcedLimits(const LaguerreSpec& spec);
control::QpFallback FallbackPolicy(const LaguerreSpec& spec);
std::vector<std::string> DesignSummary(const LaguerreSpec& spec, const control::Controller& controller);

}  // namespace uavmpc::scenario
