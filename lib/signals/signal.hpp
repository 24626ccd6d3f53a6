#pragma once
/// Scalar time signals for references and disturbances: r(t), d(t).
/// A Signal is a sum of components; each component is one of (1(·) is the unit step, t0 = time)
///   constant     c
///   step         v·1(t − t0)                                   (value v from time t0 on)
///   sequence     piecewise constant: v_i on [t_i, t_{i+1}), 0 before t_0
///   ramp         s·(t − t0) for t0 ≤ t < t0 + T, s·T after (T = duration, +inf: unbounded), 0 before
///   exponential  v·(1 − e^{−(t − t0)/τ})·1(t − t0): the exponential approach. With an initial
///                value h0 (a separate constant component) and v = −h0 it is the flare
///                h = h0 e^{−(t−t0)/τ}; with v = r_f it is the paper's roll-rate form r_f(1 − e^{−t/τ}).
///   doublet      +A on [t0, t0 + w), −A on [t0 + w, t0 + 2w), 0 elsewhere (w = width)
///   segments     a continuous chain of segments i = 0 … n−1 starting at t_i (strictly increasing):
///                each starts from the value the chain has at t_i (value0 before t_0) and is
///                  step:        jumps to v_i and holds it
///                  ramp:        moves linearly to v_i over the segment's duration T_i, then holds
///                  exponential: approaches v_i as  v_i + (start − v_i) e^{−(t − t_i)/τ_i}
///   held         v_j on [t0 + jT, t0 + (j+1)T), T = width; the first value before t0, the last
///                after the end (a sampled random sequence, e.g. a turbulence gust, times `value`)
///   table        linear interpolation in (t_j, v_j) (a CSV file in a scenario), held constant
///                before the first and after the last point
/// Switching instants are compared with a tolerance of 1e-9·max(1, |t0|) so that a step at
/// t0 = 3 s is seen by the sample k = 30 of Δt = 0.1 s even though 30·0.1 ≠ 3 in floating point.
#include <limits>
#include <string>
#include <vector>

namespace uavmpc::signals {

struct Segment {
  enum class Kind { kStep, kRamp, kExponential };
  Kind kind = Kind::kStep;
  double time = 0.0;      ///< start t_i [s]
  double value = 0.0;     ///< target v_i
  double duration = 0.0;  ///< ramp: T_i > 0 [s]
  double tau = 0.0;       ///< exponential: τ_i > 0 [s]
};

struct SignalComponent {
  enum class Kind { kConstant, kStep, kSequence, kRamp, kExponential, kDoublet, kSegments, kTable, kHeld };
  Kind kind = Kind::kConstant;
  double value = 0.0;  ///< constant value, step height, ramp slope [unit/s], exponential final
                       ///< change, doublet amplitude, segments: value before the first segment
  double time = 0.0;   ///< start time t0 [s]
  double duration = std::numeric_limits<double>::infinity();  ///< ramp duration T [s]
  double tau = 0.0;                                           ///< exponential time constant τ > 0 [s]
  double width = 0.0;          ///< doublet half-width w > 0 [s]; held: the hold period T > 0 [s]
  std::vector<double> times;   ///< sequence / table times (strictly increasing) [s]
  std::vector<double> values;  ///< sequence / table values, one per time
  std::vector<Segment> segments;
  std::string source;  ///< table: the file as written in the scenario (for --print-config)
  std::string column;  ///< table: the value column's header name (empty: the second column)
};

class Signal {
 public:
  Signal() = default;
  explicit Signal(std::vector<SignalComponent> components);
  static Signal Constant(double value);
  static Signal Step(double time, double value);

  double Evaluate(double t) const;
  const std::vector<SignalComponent>& components() const { return components_; }
  bool is_zero() const { return components_.empty(); }

 private:
  std::vector<SignalComponent> components_;
  /// segments: the chain's value at the start of each segment (computed once), per component.
  std::vector<std::vector<double>> segment_starts_;
};

const char* ToString(SignalComponent::Kind kind);
const char* ToString(Segment::Kind kind);

}  // namespace uavmpc::signals
