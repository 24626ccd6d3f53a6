#pragma once
/// Dryden and von Kármán atmospheric turbulence (MIL-F-8785C, MIL-HDBK-1797; design notes in
/// docs/missions.md, "Turbulence"): gusts u_g, v_g, w_g [m/s] and rotary p_g, r_g [rad/s].
///
/// Intensities and scale lengths (h in ft):
///   low altitude h < 1000 ft (h clipped at 10 ft): L_w = h, L_u = L_v = h/(0.177 + 0.000823h)^1.2,
///     σ_w = 0.1·W20, σ_u = σ_v = σ_w/(0.177 + 0.000823h)^0.4 (W20: wind speed at 20 ft = 6 m);
///   medium/high altitude h > 2000 ft: L = 1750 ft (Dryden) or 2500 ft (von Kármán), σ_u = σ_v = σ_w
///     from the probability-of-exceedance table (MIL-F-8785C Fig. 7, light 10⁻², moderate 10⁻³,
///     severe 10⁻⁵), interpolated linearly in altitude;
///   1000–2000 ft: linear interpolation of σ and L between the two models at 1000 and 2000 ft.
///
/// Forming filters, driven by independent white noises n_u, n_v, n_w, n_p of unit one-sided PSD
/// (two-sided intensity q = π: the "noise scaling" pitfall), V airspeed, b wingspan:
///   Dryden 8785C  H_u = σ_u √(2L_u/πV) / (1 + (L_u/V)s)
///                 H_v = σ_v √(L_v/πV) (1 + √3(L_v/V)s)/(1 + (L_v/V)s)²,  H_w likewise with w
///   Dryden 1797   the same spectra written with half scale lengths L' (2L'_v = L_v, 2L'_w = L_w):
///                 H_v = σ_v √(2L'_v/πV)(1 + 2√3(L'_v/V)s)/(1 + 2(L'_v/V)s)²  (algebraically equal)
///   von Kármán    (rational approximation, a = L/V; within −4.5/+2.8 % of the spectra for
///                 ω ≤ 10V/L, 0.96–0.97 σ² of the variance)
///                 H_u = σ_u √(2L_u/πV)(1 + 0.25a s)/(1 + 1.357a s + 0.1987a²s²)
///                 H_{v,w} = σ √(L/πV)(1 + 2.7478a s + 0.3398a²s²)/(1 + 2.9958a s + 1.9754a²s² + 0.1539a³s³)
///   rotary (all models) H_p = σ_w √(0.8/V)(π/4b)^{1/6} / (L_w^{1/3}(1 + (4b/πV)s))  on n_p,
///                 H_r = −(s/V)/(1 + (3b/πV)s) · H_v  on n_v (the "+q −r" sign variant).
/// Discretisation (exact, Van Loan 1978): all filters in one state space ẋ = A x + B n, g = C x
/// (n_x states, 4 noises, 5 gusts), at the noise period T:
///   exp([−A  qBBᵀ; 0  Aᵀ]·T) = [·  M₁₂; 0  M₂₂],  A_d = M₂₂ᵀ,  Q_d = A_d M₁₂,
///   x_{j+1} = A_d x_j + S n_j,  S Sᵀ = Q_d (symmetric square root),  n_j ~ N(0, I),
/// started from the stationary covariance P = A_d P A_dᵀ + Q_d, so the gust variance is right at
/// every sample from t = 0, whatever T (the gusts are then held over each period T).
#include <array>
#include <cstdint>
#include <string>

#include "core/types.hpp"
#include "signals/gaussian.hpp"

namespace uavmpc::signals {

enum class TurbulenceModel { kDryden8785C, kDryden1797, kVonKarman };
enum class Severity { kLight, kModerate, kSevere };
enum Gust : int { kGustU = 0, kGustV = 1, kGustW = 2, kGustP = 3, kGustR = 4, kNumGusts = 5 };

const char* ToString(TurbulenceModel m);
const char* ToString(Severity s);
const char* GustName(int gust);  ///< "u", "v", "w", "p", "r"

struct TurbulenceConditions {
  TurbulenceModel model = TurbulenceModel::kDryden8785C;
  double altitude = 0.0;                 ///< h [m] above ground
  double airspeed = 0.0;                 ///< V > 0 [m/s]
  double wingspan = 0.0;                 ///< b > 0 [m]
  Severity severity = Severity::kLight;  ///< high-altitude POE level (and the default W20)
  double wind_speed_6m = -1.0;           ///< W20 [m/s]; < 0: from the severity (15, 30, 45 kt)
};

/// σ [m/s] and the MIL-F-8785C scale lengths L [m] of u, v, w.
struct TurbulenceIntensity {
  double sigma_u = 0, sigma_v = 0, sigma_w = 0;
  double length_u = 0, length_v = 0, length_w = 0;
};

TurbulenceIntensity Intensity(const TurbulenceConditions& c);

/// The forming filters as one state space (see above): A (n×n), B (n×4), C (5×n).
struct FormingFilters {
  Matrix A, B, C;
};
FormingFilters MakeFormingFilters(const TurbulenceConditions& c, const TurbulenceIntensity& i);

class TurbulenceGenerator {
 public:
  /// Design work (filters, Van Loan, square roots, stationary start) happens here.
  TurbulenceGenerator(const TurbulenceConditions& conditions, double period, std::uint64_t seed);
  /// Gusts now (5: u, v, w [m/s], p, r [rad/s]); Advance() moves one period T on. Allocation-free.
  const Vector& gusts() const { return g_; }
  void Advance();
  /// count samples of every gust: 5 × count, column j held over [jT, (j+1)T).
  Matrix Generate(Index count);

  const TurbulenceIntensity& intensity() const { return intensity_; }
  const FormingFilters& filters() const { return filters_; }
  const Matrix& discrete_transition() const { return Ad_; }
  const Matrix& discrete_noise_covariance() const { return Qd_; }
  const Matrix& stationary_covariance() const { return P_; }  ///< of x; C P Cᵀ is the gusts'
  double period() const { return period_; }

 private:
  TurbulenceIntensity intensity_;
  FormingFilters filters_;
  double period_;
  Matrix Ad_, Qd_, S_, P_;
  Vector x_, xn_, n_, g_;
  GaussianSource noise_;
};

}  // namespace uavmpc::signals
