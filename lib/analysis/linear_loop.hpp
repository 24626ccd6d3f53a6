#pragma once
/// Linear analysis of the sampled, unconstrained closed loop: the plant discretised at the
/// controller's sample period (with its input dead times), the controller's equivalent LTI model
/// (control::LinearControllerModel), the loop broken at one plant input at a time, classical and
/// disk margins, sensitivity peaks, and the closed-loop modes.
///
/// Pure numerics: no I/O. Bad arguments throw uavmpc::InvalidArgument.
///
/// Sizes: n plant model states, m plant inputs u, p plant outputs y, nb input-buffer states
/// (whole-sample dead times), nξ controller states. The sampled plant has n + nb states.
///
/// Conventions
///  * Measurement (the simulator's, lib/sim/simulator.hpp): y(t_k) = C x(t_k) + D u(t_k⁻), so the
///    sampled plant u(k) → y(k) has no direct feed-through: D multiplies the input applied just
///    before t_k (held in a buffer state). The controller may then feed y(k) through (D_y ≠ 0).
///  * Loop broken at plant input i (all other inputs closed): inject v at input i, read the
///    controller's output w = u_c,i; the loop transfer is L_i(z) = −T_{v→w}(z), so that the closed
///    loop is stable iff 1 + L_i has no zeros outside the unit circle (negative feedback, the
///    convention of MATLAB's margin/allmargin on loopsens(P, C).Li).
///  * Frequencies are in rad/s, ω ∈ (0, π/Δt]; z = e^{jωΔt}.
#include <complex>
#include <vector>

#include "control/controller.hpp"
#include "core/types.hpp"
#include "models/continuous_lti.hpp"
#include "sim/simulator.hpp"

namespace uavmpc::analysis {

using Complex = std::complex<double>;
using ComplexVector = Eigen::VectorXcd;

/// The plant sampled with a zero-order hold at Δt, input dead times included:
///   ξ(k+1) = Φ ξ(k) + Γ u(k),  y(k) = C ξ(k),  ξ = [x (n); input buffers (nb)].
/// Dead time θ_c of input c = d_c Δt + τ_c, d_c = ⌊θ_c/Δt⌋, 0 ≤ τ_c < Δt. Whole samples are
/// z^{−d} buffer states b_{c,i} = u_c(k−i); a fractional part τ_c by the modified ZOH
/// (Franklin, Powell & Workman, "Digital Control of Dynamic Systems", 3rd ed., §4.3.4, the
/// modified z-transform / "Γ1, Γ2" form of a fractional input delay): over [t_k, t_k+τ) the plant sees u_c(k−d−1), over
/// [t_k+τ, t_{k+1}) u_c(k−d):
///   x(k+1) = e^{AΔt} x(k) + Σ_c [Γ_2,c u_c(k−d_c−1) + Γ_1,c u_c(k−d_c)],
///   Γ_1,c = ∫_0^{Δt−τ} e^{Aσ} dσ B_c,   Γ_2,c = e^{A(Δt−τ)} ∫_0^{τ} e^{Aσ} dσ B_c.
/// Exact (no Padé approximation): the sampled response equals the simulator's at every t_k.
struct SampledPlant {
  Matrix Phi;                  ///< (n+nb) × (n+nb)
  Matrix Gamma;                ///< (n+nb) × m (per command: the channels' columns summed, see SamplePlant)
  Matrix C;                    ///< p × (n+nb)
  Index num_model_states = 0;  ///< n (the first states of ξ are x)
  double sample_period = 0.0;
  std::vector<int> whole_sample_delays;   ///< d_c per input (per channel)
  std::vector<double> fractional_delays;  ///< τ_c per input (per channel) [s]
};

/// The path from the control inputs u to the outputs y of the simulator's plant (its model states
/// and the first nu inputs; the disturbance filters are not driven by u), with u's dead times.
struct ControlPath {
  models::ContinuousLti plant;       ///< A n×n, B n×nu, C p×n, D p×nu (nu control channels)
  std::vector<double> input_delays;  ///< nu entries, or empty
  std::vector<Index> input_sources;  ///< per channel: its command (sim::PlantModel::input_sources; empty: one each)
};
ControlPath ControlPathOf(const sim::PlantModel& plant);

/// A: n×n, B: n×m, C: p×n, D: p×m; input_delays empty or m entries ≥ 0 [s]; Δt > 0. With input_sources
/// (m entries, sim::CommandOf) the m inputs are channels fanning the commands out: each channel is sampled
/// with its own dead time as above (its own buffer), and Γ's columns are summed per command (Γ F, F the
/// fan-out), so that u is the commands.
SampledPlant SamplePlant(const models::ContinuousLti& plant, const std::vector<double>& input_delays,
                         double sample_period, const std::vector<Index>& input_sources = {});

/// The nominal closed loop of plant and controller with r = 0: state [ξ_plant; ξ_controller],
///   A_cl = [Φ + Γ D_y M, Γ C_c; B_y M, A_c],  M = C (output feedback) or [I_n 0] (state feedback).
/// Size (n+nb+nξ)². Throws InvalidArgument if the sizes or sample periods disagree.
Matrix ClosedLoopMatrix(const SampledPlant& plant, const control::LinearControllerModel& controller);

/// A SISO discrete LTI: L(z) = C (zI − A)^{-1} B + D. A: n×n, B: n×1, C: 1×n.
struct SisoDiscrete {
  Matrix A, B, C;
  double D = 0.0;
  double sample_period = 0.0;
};

/// The loop transfer L_i(z) at plant input i (see the conventions above), states [ξ_plant; ξ_c]:
///   A_L = [Φ + Γ P D_y M, Γ P C_c; B_y M, A_c],  B_L = [Γ e_i; 0],  C_L = −e_iᵀ [D_y M, C_c],
/// with P = I − e_i e_iᵀ (every other input closed). Closing v = −(−w) gives ClosedLoopMatrix.
SisoDiscrete BreakLoopAtInput(const SampledPlant& plant, const control::LinearControllerModel& controller, Index input);

/// The loop transfer L_o,j(z) at plant output j, for an output-feedback controller (not
/// feeds_back_state): the controller reads v in place of y_j (every other output closed), w = y_j:
///   A_L = [Φ + Γ D_y P C, Γ C_c; B_y P C, A_c],  B_L = [Γ D_y e_j; B_y e_j],  C_L = −[e_jᵀ C, 0],
/// with P = I − e_j e_jᵀ (p×p). Closing v = w gives ClosedLoopMatrix; for a SISO loop L_o = L_i.
/// Throws InvalidArgument for a state-feedback controller (it reads no output).
SisoDiscrete BreakLoopAtOutput(const SampledPlant& plant, const control::LinearControllerModel& controller,
                               Index output);

/// Frequency response of a SISO discrete system, O(n²) per frequency after one O(n³) reduction
/// of A to Hessenberg form (Laub 1981, "Efficient multivariable frequency response computations").
class FrequencyResponse {
 public:
  explicit FrequencyResponse(const SisoDiscrete& system);
  /// L(z) at an arbitrary complex z; ±inf (both parts) if z is numerically an eigenvalue of A.
  Complex AtZ(Complex z) const;
  /// L(e^{jωΔt}).
  Complex At(double omega) const;
  double sample_period() const { return dt_; }

 private:
  Eigen::MatrixXcd H_;   // Hessenberg form QᵀAQ
  ComplexVector b_, c_;  // Qᵀ B, (C Q)ᵀ
  double d_ = 0.0, dt_ = 0.0;
};

/// A crossing of the loop's frequency response.
struct Crossing {
  double frequency = 0.0;  ///< ω [rad/s]
  double margin = 0.0;     ///< gain crossing: phase margin [deg]; phase crossing: gain margin 1/|L| (absolute)
};

struct MarginOptions {
  int points_per_decade = 400;    ///< logarithmic grid density
  double lowest_fraction = 1e-5;  ///< grid from lowest_fraction·π/Δt to π/Δt
};

/// Stability margins of one loop (MATLAB margin/allmargin and Seiler, Packard & Gahinet, "An
/// introduction to disk margins", IEEE Control Systems Magazine 40(5), 2020). Every frequency
/// is refined by bisection (crossings) or golden-section search (peaks) to ~1e-12 relative on a
/// logarithmic grid that also contains the angles of every open- and closed-loop pole with
/// |z| > 0.5, so lightly damped resonances are not stepped over.
///  gain margin   over the phase crossings (Im L = 0, Re L < 0, including ω = π/Δt and ω = 0
///                when L is real and negative there): 1/|L|; the reported one is the crossing
///                closest to 0 dB (|log GM| smallest, as MATLAB's margin). +inf: none.
///  phase margin  over the gain crossings |L| = 1: 180° + ∠L wrapped to (−180°, 180°]; the
///                reported one has the smallest |PM|. +inf: none.
///  delay margin  min over the gain crossings of (PM mod 360°)[rad] / ω_c, in s and in samples
///                (÷ Δt). The extra delay is modelled as e^{−jωτ} on the loop: exact for whole
///                samples (z^{−k}), the usual continuous interpretation for fractional ones.
///                NaN if the nominal loop is unstable; +inf if there is no gain crossing.
///  sensitivity   M_s = max |1/(1+L)| (1/M_s: the distance of the Nyquist curve to −1),
///                M_t = max |L/(1+L)|, and their frequencies.
///  disk margin   balanced (skew σ = 0): α = 1/max|S − ½|; the loop stays stable for every
///                gain f = (1+δ/2)/(1−δ/2), |δ| < α: gains within
///                [(1−α/2)/(1+α/2), (1+α/2)/(1−α/2)] (upper +inf if α ≥ 2) and phases within
///                ±2·atan(α/2) simultaneously. NaN if the nominal loop is unstable.
struct LoopMargins {
  bool closed_loop_stable = false;
  double spectral_radius = 0.0;  ///< max |z| over the closed-loop poles
  std::vector<Crossing> gain_crossings, phase_crossings;
  double gain_margin = 0.0, gain_margin_frequency = 0.0;    ///< absolute; +inf / NaN frequency if none
  double phase_margin = 0.0, phase_margin_frequency = 0.0;  ///< [deg]; +inf / NaN frequency if none
  double delay_margin = 0.0, delay_margin_samples = 0.0;    ///< [s], [samples]
  double sensitivity_peak = 0.0, sensitivity_peak_frequency = 0.0;
  double complementary_peak = 0.0, complementary_peak_frequency = 0.0;
  double disk_alpha = 0.0, disk_frequency = 0.0;
  double disk_gain_low = 0.0, disk_gain_high = 0.0;  ///< absolute
  double disk_phase = 0.0;                           ///< [deg]
};

/// Margins of the SISO loop L (discrete, L.sample_period > 0). closed_loop: the matrix whose
/// eigenvalues decide nominal stability (e.g. ClosedLoopMatrix; if empty, L.A + L.B (−L.C) for
/// D = 0 is used).
LoopMargins ComputeMargins(const SisoDiscrete& loop, const Matrix& closed_loop = Matrix(),
                           const MarginOptions& options = {});

/// 20 log10(x).
double ToDecibel(double absolute);

/// The curves of one broken loop for Bode, Nichols and sensitivity figures (issue 14, item 3):
/// on the frequencies ω (rad/s, increasing, in (0, π/Δt]), L = L(e^{jωΔt}), S = 1/(1+L),
/// T = L/(1+L):
///   magnitude_db = 20 log10 |L|, phase_deg = ∠L unwrapped along ω (continuous, starting from the
///   principal value in (−180°, 180°] at the lowest frequency; MATLAB's bode unwraps the same
///   way), sensitivity_db = 20 log10 |S|, complementary_db = 20 log10 |T|.
/// Frequencies where L is not finite (a pole of L on the unit circle) are left out.
struct LoopResponse {
  std::vector<double> omega, magnitude_db, phase_deg, sensitivity_db, complementary_db;
};
/// The curves on `omega` (sorted increasing, each in (0, π/Δt]).
LoopResponse ComputeLoopResponse(const SisoDiscrete& loop, const std::vector<double>& omega);
/// A plotting grid: `points_per_decade` log-spaced from lowest_fraction·π/Δt to π/Δt, merged with
/// the `extra` frequencies inside that range (e.g. the margins' crossings and peaks, so that a
/// marker sits on its curve).
std::vector<double> LoopFrequencyGrid(double sample_period, int points_per_decade, double lowest_fraction,
                                      const std::vector<double>& extra = {});

/// A discrete pole mapped to the s-plane by s = ln(z)/Δt (principal logarithm: a negative real
/// z gives Im s = π/Δt), with MATLAB damp's definitions: ω_n = |s|, ζ = −Re(s)/|s|,
/// time constant τ = 1/|Re s| (decay when stable, growth when not), time to half (stable) or to
/// double (unstable) ln 2/|Re s|. A pole with |z| < 1e-10 is "at the origin" (dead-beat: s = −∞;
/// ζ = 1, ω_n = +inf, τ = 0).
struct Mode {
  Complex z;
  Complex s;
  double magnitude = 0.0;  ///< |z|
  double damping = 0.0, natural_frequency = 0.0, time_constant = 0.0, time_to_half_or_double = 0.0;
  bool stable = true;  ///< |z| < 1
  bool at_origin = false;
};
Mode ModeOfDiscretePole(Complex z, double sample_period);
/// A continuous pole s (ζ, ω_n, τ as above; stable iff Re s < 0).
Mode ModeOfContinuousPole(Complex s);

/// Eigenvalues of a real square matrix A (n×n). The eigenvalue 0 is deflated first by
/// Kublanovskaya's staircase (repeated orthogonal deflation of the numerical null space found by an
/// SVD — Eigen's divide-and-conquer BDCSVD: a Jordan chain of length N deflates one vector per
/// step, N SVDs, 4× faster than JacobiSVD for the 62-state DMC loop —, rank
/// tolerance 1e-9·max(1, ‖A‖₂); Kublanovskaya 1966, Golub & Wilkinson 1976 "Ill-conditioned
/// eigensystems and the computation of the Jordan canonical form" §10): the DMC prediction is a
/// shift register, a nilpotent Jordan block of size ~N whose zero eigenvalues plain QR returns
/// scattered on a circle of radius ~ε^{1/N} (≈ 0.54 for N = 60). The rest is Eigen's real QR on
/// the nonsingular remainder. Backward error ≤ the tolerance (rounding accumulates along a long
/// Jordan chain: for N = 60 the last deflated residual is ~1e-10·‖A‖), so a well-conditioned
/// eigenvalue is exact to ~1e-9·‖A‖ and an eigenvalue below that is reported as 0. zero_count (optional): how many
/// zeros were deflated; they are the last entries of the result.
ComplexVector Eigenvalues(const Matrix& A, Index* zero_count = nullptr);

/// Eigenvalues (as Eigenvalues()) sorted by decreasing magnitude, conjugate pairs adjacent
/// (positive imaginary part first).
ComplexVector SortedEigenvalues(const Matrix& A);

/// Closed-loop modes of the sampled loop, sorted by decreasing |z|.
std::vector<Mode> ClosedLoopModes(const SampledPlant& plant, const control::LinearControllerModel& controller);

}  // namespace uavmpc::analysis
