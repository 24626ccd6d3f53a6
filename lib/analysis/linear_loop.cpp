#include "analysis/linear_loop.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "core/linalg.hpp"
#include "models/discretize.hpp"

namespace uavmpc::analysis {
namespace {

/// ZOH of the single-column model (A, b) over h: Φ(h) = e^{Ah}, Γ(h) = ∫_0^h e^{Aσ}dσ b.
std::pair<Matrix, Vector> Zoh(const Matrix& A, const Vector& b, double h) {
  const Index n = A.rows();
  if (h <= 0.0) return {Matrix::Identity(n, n), Vector::Zero(n)};
  const auto d = models::DiscretizeZoh(models::ContinuousLti(A, b, Matrix::Zero(0, n), Matrix::Zero(0, 1)), h);
  return {d.Phi, d.Gamma.col(0)};
}

/// Measurement map of the controller: y (output feedback) or the plant model's states.
Matrix MeasurementMap(const SampledPlant& plant, const control::LinearControllerModel& c) {
  const Index ns = plant.Phi.rows();
  if (!c.feeds_back_state) return plant.C;
  Matrix M = Matrix::Zero(plant.num_model_states, ns);
  M.leftCols(plant.num_model_states).setIdentity();
  return M;
}

void CheckLoop(const SampledPlant& plant, const control::LinearControllerModel& c) {
  const Index m = plant.Gamma.cols();
  const Index nc = c.A.rows();
  const Index ny = c.feeds_back_state ? plant.num_model_states : plant.C.rows();
  UAVMPC_DEMAND(c.A.cols() == nc && c.By.rows() == nc && c.C.cols() == nc && c.C.rows() == m && c.Dy.rows() == m &&
                    c.By.cols() == ny && c.Dy.cols() == ny,
                "the controller's matrices do not match the plant (" + std::to_string(m) + " inputs, " +
                    std::to_string(ny) + " measurements)");
  UAVMPC_DEMAND(std::abs(c.sample_period - plant.sample_period) <= 1e-9 * plant.sample_period,
                "the controller and the sampled plant have different sample periods");
}

/// Hessenberg solve (zI − H) x = b with partial pivoting between adjacent rows; returns c·x.
Complex HessenbergTransfer(const Eigen::MatrixXcd& H, const ComplexVector& b, const ComplexVector& c, Complex z) {
  const Index n = H.rows();
  if (n == 0) return 0.0;
  Eigen::MatrixXcd M = -H;
  M.diagonal().array() += z;
  ComplexVector x = b;
  const double scale = std::max(1.0, H.cwiseAbs().maxCoeff()) * 1e-15;
  for (Index k = 0; k + 1 < n; ++k) {
    if (std::abs(M(k + 1, k)) > std::abs(M(k, k))) {
      M.row(k).tail(n - k).swap(M.row(k + 1).tail(n - k));
      std::swap(x(k), x(k + 1));
    }
    if (std::abs(M(k, k)) <= scale) return {kInf, kInf};
    const Complex l = M(k + 1, k) / M(k, k);
    if (l != Complex(0.0)) {
      M.row(k + 1).tail(n - k) -= l * M.row(k).tail(n - k);
      x(k + 1) -= l * x(k);
    }
  }
  for (Index k = n - 1; k >= 0; --k) {
    if (std::abs(M(k, k)) <= scale) return {kInf, kInf};
    Complex v = x(k);
    for (Index j = k + 1; j < n; ++j) v -= M(k, j) * x(j);
    x(k) = v / M(k, k);
  }
  return (c.array() * x.array()).sum();  // cᵀx (no conjugation)
}

/// Bisection for a sign change of f on [a, b] (f(a)·f(b) < 0), in log ω.
double Bisect(const std::function<double(double)>& f, double a, double b) {
  double fa = f(a);
  for (int it = 0; it < 200 && (b - a) > 1e-14 * b; ++it) {
    const double mid = std::sqrt(a * b);
    const double fm = f(mid);
    if (fm == 0.0) return mid;
    if ((fm < 0) == (fa < 0)) {
      a = mid;
      fa = fm;
    } else {
      b = mid;
    }
  }
  return std::sqrt(a * b);
}

/// Golden-section maximisation of f on [a, b] in log ω; returns the argmax.
double GoldenMax(const std::function<double(double)>& f, double a, double b) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double la = std::log(a), lb = std::log(b);
  double l1 = lb - g * (lb - la), l2 = la + g * (lb - la);
  double f1 = f(std::exp(l1)), f2 = f(std::exp(l2));
  for (int it = 0; it < 200 && (lb - la) > 1e-13; ++it) {
    if (f1 < f2) {
      la = l1;
      l1 = l2;
      f1 = f2;
      l2 = la + g * (lb - la);
      f2 = f(std::exp(l2));
    } else {
      lb = l2;
      l2 = l1;
      f2 = f1;
      l1 = lb - g * (lb - la);
      f1 = f(std::exp(l1));
    }
  }
  return std::exp(0.5 * (la + lb));
}

double WrapDegrees(double deg) {
  double w = std::fmod(deg + 180.0, 360.0);
  if (w <= 0.0) w += 360.0;
  return w - 180.0;  // (−180, 180]
}

}  // namespace

ControlPath ControlPathOf(const sim::PlantModel& pm) {
  const Index nm = pm.num_model_states < 0 ? pm.model.num_states() : pm.num_model_states;
  const Index nu = pm.num_control_inputs;
  ControlPath path{models::ContinuousLti(pm.model.A().topLeftCorner(nm, nm), pm.model.B().topLeftCorner(nm, nu),
                                         pm.model.C().leftCols(nm), pm.model.D().leftCols(nu)),
                   {},
                   pm.input_sources};
  const auto n = std::min<std::size_t>(static_cast<std::size_t>(nu), pm.input_delays.size());
  path.input_delays.assign(pm.input_delays.begin(), pm.input_delays.begin() + static_cast<std::ptrdiff_t>(n));
  return path;
}

SampledPlant SamplePlant(const models::ContinuousLti& plant, const std::vector<double>& input_delays, double dt,
                         const std::vector<Index>& input_sources) {
  UAVMPC_DEMAND(std::isfinite(dt) && dt > 0.0, "the sample period must be > 0");
  const Index n = plant.num_states(), m = plant.num_inputs(), p = plant.num_outputs();
  UAVMPC_DEMAND(input_delays.empty() || static_cast<Index>(input_delays.size()) == m,
                "input_delays must be empty or have one entry per input");
  SampledPlant sp;
  sp.sample_period = dt;
  sp.num_model_states = n;
  sp.whole_sample_delays.assign(static_cast<std::size_t>(m), 0);
  sp.fractional_delays.assign(static_cast<std::size_t>(m), 0.0);
  // Buffer length per input: d_c, plus one for u_c(k−d_c−1) when a fractional part or D needs it.
  std::vector<Index> buffer(static_cast<std::size_t>(m), 0), offset(static_cast<std::size_t>(m), 0);
  Index nb = 0;
  for (Index c = 0; c < m; ++c) {
    const double theta = input_delays.empty() ? 0.0 : input_delays[static_cast<std::size_t>(c)];
    UAVMPC_DEMAND(std::isfinite(theta) && theta >= 0.0, "input delays must be finite and >= 0");
    int d = static_cast<int>(std::floor(theta / dt + 1e-9));
    double tau = theta - d * dt;
    if (tau < 1e-12 * dt) tau = 0.0;
    const auto cc = static_cast<std::size_t>(c);
    sp.whole_sample_delays[cc] = d;
    sp.fractional_delays[cc] = tau;
    const bool needs_older = tau > 0.0 || !plant.D().col(c).isZero(0.0);
    buffer[cc] = d + (needs_older ? 1 : 0);
    offset[cc] = n + nb;
    nb += buffer[cc];
  }
  const Index ns = n + nb;
  sp.Phi = Matrix::Zero(ns, ns);
  sp.Gamma = Matrix::Zero(ns, m);
  sp.C = Matrix::Zero(p, ns);
  if (n > 0) {
    sp.Phi.topLeftCorner(n, n) = Zoh(plant.A(), Vector::Zero(n), dt).first;
    sp.C.leftCols(n) = plant.C();
  }
  for (Index c = 0; c < m; ++c) {
    const auto cc = static_cast<std::size_t>(c);
    const int d = sp.whole_sample_delays[cc];
    const double tau = sp.fractional_delays[cc];
    // Place a row-vector coefficient g (n) on "u_c(k − lag)": the input itself or a buffer state.
    auto place = [&](const Vector& g, int lag) {
      if (n == 0 || g.isZero(0.0)) return;
      if (lag == 0)
        sp.Gamma.block(0, c, n, 1) += g;
      else
        sp.Phi.block(0, offset[cc] + lag - 1, n, 1) += g;
    };
    if (n > 0) {
      const Vector b = plant.B().col(c);
      const auto [phi1, g1] = Zoh(plant.A(), b, dt - tau);  // u_c(k−d) over [t_k+τ, t_{k+1})
      place(g1, d);
      if (tau > 0.0) {
        const auto g2 = Zoh(plant.A(), b, tau).second;  // u_c(k−d−1) over [t_k, t_k+τ)
        place(phi1 * g2, d + 1);
      }
    }
    // Buffers: b_1⁺ = u_c(k), b_i⁺ = b_{i−1}.
    if (buffer[cc] > 0) {
      sp.Gamma(offset[cc], c) = 1.0;
      for (Index i = 1; i < buffer[cc]; ++i) sp.Phi(offset[cc] + i, offset[cc] + i - 1) = 1.0;
    }
    // Output feed-through acts on u_c(t_k⁻) = u_c(k − d − 1).
    if (!plant.D().col(c).isZero(0.0)) sp.C.col(offset[cc] + d) += plant.D().col(c);
  }
  if (!input_sources.empty()) {  // Γ F: the channels' columns summed per command
    UAVMPC_DEMAND(static_cast<Index>(input_sources.size()) == m, "input_sources must have one entry per input");
    const Index commands = sim::NumCommands(input_sources, m);
    Matrix G = Matrix::Zero(ns, commands);
    for (Index c = 0; c < m; ++c) G.col(input_sources[static_cast<std::size_t>(c)]) += sp.Gamma.col(c);
    sp.Gamma = std::move(G);
  }
  return sp;
}

Matrix ClosedLoopMatrix(const SampledPlant& plant, const control::LinearControllerModel& c) {
  CheckLoop(plant, c);
  const Index ns = plant.Phi.rows(), nc = c.A.rows();
  const Matrix M = MeasurementMap(plant, c);
  Matrix A(ns + nc, ns + nc);
  A.topLeftCorner(ns, ns) = plant.Phi + plant.Gamma * c.Dy * M;
  A.topRightCorner(ns, nc) = plant.Gamma * c.C;
  A.bottomLeftCorner(nc, ns) = c.By * M;
  A.bottomRightCorner(nc, nc) = c.A;
  return A;
}

SisoDiscrete BreakLoopAtInput(const SampledPlant& plant, const control::LinearControllerModel& c, Index input) {
  CheckLoop(plant, c);
  const Index m = plant.Gamma.cols();
  UAVMPC_DEMAND(input >= 0 && input < m, "input index out of range");
  const Index ns = plant.Phi.rows(), nc = c.A.rows();
  const Matrix M = MeasurementMap(plant, c);
  Matrix P = Matrix::Identity(m, m);
  P(input, input) = 0.0;
  SisoDiscrete L;
  L.sample_period = plant.sample_period;
  L.A.resize(ns + nc, ns + nc);
  L.A.topLeftCorner(ns, ns) = plant.Phi + plant.Gamma * P * c.Dy * M;
  L.A.topRightCorner(ns, nc) = plant.Gamma * P * c.C;
  L.A.bottomLeftCorner(nc, ns) = c.By * M;
  L.A.bottomRightCorner(nc, nc) = c.A;
  L.B = Matrix::Zero(ns + nc, 1);
  L.B.topRows(ns) = plant.Gamma.col(input);
  L.C.resize(1, ns + nc);
  L.C.leftCols(ns) = -(c.Dy.row(input) * M);
  L.C.rightCols(nc) = -c.C.row(input);
  L.D = 0.0;
  return L;
}

SisoDiscrete BreakLoopAtOutput(const SampledPlant& plant, const control::LinearControllerModel& c, Index output) {
  CheckLoop(plant, c);
  UAVMPC_DEMAND(!c.feeds_back_state, "a loop at a plant output needs an output-feedback controller");
  const Index p = plant.C.rows();
  UAVMPC_DEMAND(output >= 0 && output < p, "output index out of range");
  const Index ns = plant.Phi.rows(), nc = c.A.rows();
  Matrix P = Matrix::Identity(p, p);
  P(output, output) = 0.0;
  const Matrix PC = P * plant.C;
  SisoDiscrete L;
  L.sample_period = plant.sample_period;
  L.A.resize(ns + nc, ns + nc);
  L.A.topLeftCorner(ns, ns) = plant.Phi + plant.Gamma * c.Dy * PC;
  L.A.topRightCorner(ns, nc) = plant.Gamma * c.C;
  L.A.bottomLeftCorner(nc, ns) = c.By * PC;
  L.A.bottomRightCorner(nc, nc) = c.A;
  L.B.resize(ns + nc, 1);
  L.B.topRows(ns) = plant.Gamma * c.Dy.col(output);
  L.B.bottomRows(nc) = c.By.col(output);
  L.C = Matrix::Zero(1, ns + nc);
  L.C.leftCols(ns) = -plant.C.row(output);
  L.D = 0.0;
  return L;
}

LoopResponse ComputeLoopResponse(const SisoDiscrete& loop, const std::vector<double>& omega) {
  const FrequencyResponse fr(loop);
  const double nyquist = kPi / loop.sample_period;
  LoopResponse r;
  double previous = kNaN;
  for (std::size_t k = 0; k < omega.size(); ++k) {
    const double w = omega[k];
    UAVMPC_DEMAND(w > 0.0 && w <= nyquist * (1.0 + 1e-12), "loop response frequencies must lie in (0, pi/dt]");
    UAVMPC_DEMAND(k == 0 || w > omega[k - 1], "loop response frequencies must increase");
    const Complex L = fr.At(w);
    if (!std::isfinite(L.real()) || !std::isfinite(L.imag())) continue;
    double phase = std::arg(L) * 180.0 / kPi;
    if (std::isnan(previous)) {
      if (phase <= -180.0) phase += 360.0;  // (−180°, 180°] at the first frequency
    } else {
      phase += 360.0 * std::round((previous - phase) / 360.0);  // continuous along ω
    }
    previous = phase;
    r.omega.push_back(w);
    r.magnitude_db.push_back(ToDecibel(std::abs(L)));
    r.phase_deg.push_back(phase);
    r.sensitivity_db.push_back(ToDecibel(1.0 / std::abs(1.0 + L)));
    r.complementary_db.push_back(ToDecibel(std::abs(L / (1.0 + L))));
  }
  return r;
}

std::vector<double> LoopFrequencyGrid(double sample_period, int points_per_decade, double lowest_fraction,
                                      const std::vector<double>& extra) {
  UAVMPC_DEMAND(sample_period > 0 && points_per_decade > 0 && lowest_fraction > 0 && lowest_fraction < 1,
                "invalid frequency grid");
  const double nyquist = kPi / sample_period, lo = lowest_fraction * nyquist;
  const int n = static_cast<int>(std::ceil(-std::log10(lowest_fraction) * points_per_decade));
  std::vector<double> w;
  for (int i = 0; i <= n; ++i) w.push_back(lo * std::pow(nyquist / lo, static_cast<double>(i) / n));
  w.back() = nyquist;
  for (double x : extra)
    if (std::isfinite(x) && x >= lo && x <= nyquist) w.push_back(x);
  std::sort(w.begin(), w.end());
  w.erase(std::unique(w.begin(), w.end(), [](double a, double b) { return std::abs(a - b) <= 1e-12 * b; }), w.end());
  return w;
}

FrequencyResponse::FrequencyResponse(const SisoDiscrete& s) : d_(s.D), dt_(s.sample_period) {
  const Index n = s.A.rows();
  UAVMPC_DEMAND(s.A.cols() == n && s.B.rows() == n && s.B.cols() == 1 && s.C.rows() == 1 && s.C.cols() == n,
                "the loop must be SISO with consistent sizes");
  UAVMPC_DEMAND(dt_ > 0.0, "the loop needs a sample period > 0");
  if (n == 0) {
    H_.resize(0, 0);
    b_.resize(0);
    c_.resize(0);
    return;
  }
  Eigen::HessenbergDecomposition<Matrix> hd(s.A);
  const Matrix Q = hd.matrixQ();
  H_ = hd.matrixH().cast<Complex>();
  b_ = (Q.transpose() * s.B).col(0).cast<Complex>();
  c_ = (s.C * Q).row(0).transpose().cast<Complex>();
}

Complex FrequencyResponse::AtZ(Complex z) const {
  const Complex v = HessenbergTransfer(H_, b_, c_, z);
  return v + d_;
}

Complex FrequencyResponse::At(double omega) const { return AtZ(std::polar(1.0, omega * dt_)); }

double ToDecibel(double absolute) { return 20.0 * std::log10(absolute); }

ComplexVector Eigenvalues(const Matrix& A, Index* zero_count) {
  UAVMPC_DEMAND(A.rows() == A.cols(), "the matrix must be square");
  Matrix B = A;
  Index zeros = 0;
  if (A.rows() > 0) {
    const double tol = 1e-9 * std::max(1.0, linalg::DivideAndConquerSvd(A, false).values(0));
    // Kublanovskaya's staircase for the eigenvalue 0: deflate the numerical null space by an
    // orthogonal similarity until the remaining block is nonsingular.
    while (B.rows() > 0) {
      const linalg::SingularDecomposition svd = linalg::DivideAndConquerSvd(B, true);
      const Vector& sv = svd.values;  // decreasing
      Index r = 0;
      while (r < sv.size() && sv(sv.size() - 1 - r) <= tol) ++r;
      if (r == 0) break;
      const Index n = B.rows();
      Matrix Q(n, n);
      Q.leftCols(r) = svd.V.rightCols(r);
      Q.rightCols(n - r) = svd.V.leftCols(n - r);
      const Matrix T = Q.transpose() * B * Q;
      B = T.bottomRightCorner(n - r, n - r);
      zeros += r;
    }
  }
  if (zero_count) *zero_count = zeros;
  ComplexVector out(A.rows());
  out.setZero();
  if (B.rows() > 0) {
    out.head(B.rows()) = linalg::Eigenvalues(B);
  }
  return out;
}

ComplexVector SortedEigenvalues(const Matrix& A) {
  const ComplexVector e = Eigenvalues(A, nullptr);
  std::vector<Complex> v(e.data(), e.data() + e.size());
  std::sort(v.begin(), v.end(), [](const Complex& a, const Complex& b) {
    const double ma = std::abs(a), mb = std::abs(b);
    if (std::abs(ma - mb) > 1e-12 * std::max(1.0, ma)) return ma > mb;
    if (std::abs(a.real() - b.real()) > 1e-12 * std::max(1.0, ma)) return a.real() > b.real();
    return a.imag() > b.imag();
  });
  ComplexVector out(static_cast<Index>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) out(static_cast<Index>(i)) = v[i];
  return out;
}

Mode ModeOfContinuousPole(Complex s) {
  Mode m;
  m.s = s;
  m.z = Complex(kNaN, kNaN);
  m.magnitude = kNaN;
  m.natural_frequency = std::abs(s);
  m.damping = m.natural_frequency > 0 ? -s.real() / m.natural_frequency : -1.0;
  if (m.natural_frequency == 0.0) m.damping = kNaN;
  m.stable = s.real() < 0.0;
  const double sigma = std::abs(s.real());
  m.time_constant = sigma > 0 ? 1.0 / sigma : kInf;
  m.time_to_half_or_double = sigma > 0 ? std::log(2.0) / sigma : kInf;
  return m;
}

Mode ModeOfDiscretePole(Complex z, double dt) {
  UAVMPC_DEMAND(dt > 0.0, "the sample period must be > 0");
  Mode m;
  if (std::abs(z) < 1e-10) {
    m.z = z;
    m.s = Complex(-kInf, 0.0);
    m.magnitude = std::abs(z);
    m.at_origin = true;
    m.stable = true;
    m.damping = 1.0;
    m.natural_frequency = kInf;
    m.time_constant = 0.0;
    m.time_to_half_or_double = 0.0;
    return m;
  }
  m = ModeOfContinuousPole(std::log(z) / dt);
  m.z = z;
  m.magnitude = std::abs(z);
  m.stable = m.magnitude < 1.0;
  return m;
}

std::vector<Mode> ClosedLoopModes(const SampledPlant& plant, const control::LinearControllerModel& c) {
  const ComplexVector z = SortedEigenvalues(ClosedLoopMatrix(plant, c));
  std::vector<Mode> modes;
  for (Index i = 0; i < z.size(); ++i) modes.push_back(ModeOfDiscretePole(z(i), plant.sample_period));
  return modes;
}

LoopMargins ComputeMargins(const SisoDiscrete& loop, const Matrix& closed_loop, const MarginOptions& opt) {
  UAVMPC_DEMAND(opt.points_per_decade >= 10 && opt.lowest_fraction > 0 && opt.lowest_fraction < 1,
                "bad margin options");
  const double dt = loop.sample_period;
  const FrequencyResponse fr(loop);
  const double w_nyq = kPi / dt;
  LoopMargins r;
  // Nominal stability.
  Matrix Acl = closed_loop;
  if (Acl.size() == 0) Acl = loop.A - loop.B * loop.C / (1.0 + loop.D);
  const ComplexVector cl = SortedEigenvalues(Acl);
  r.spectral_radius = cl.size() ? std::abs(cl(0)) : 0.0;
  r.closed_loop_stable = r.spectral_radius < 1.0;

  // The grid: logarithmic, plus the angles of poles near the unit circle.
  const double w_lo = opt.lowest_fraction * w_nyq;
  const int decades = static_cast<int>(std::ceil(-std::log10(opt.lowest_fraction)));
  const int count = decades * opt.points_per_decade;
  std::vector<double> grid;
  grid.reserve(static_cast<std::size_t>(count) + 64);
  for (int i = 0; i <= count; ++i) grid.push_back(w_lo * std::pow(w_nyq / w_lo, static_cast<double>(i) / count));
  auto add_poles = [&](const ComplexVector& poles) {
    for (Index i = 0; i < poles.size(); ++i) {
      if (std::abs(poles(i)) < 0.5) continue;
      const double w = std::abs(std::arg(poles(i))) / dt;
      for (double f : {0.98, 0.995, 0.999, 1.0, 1.001, 1.005, 1.02})
        if (w * f > w_lo && w * f < w_nyq) grid.push_back(w * f);
    }
  };
  add_poles(cl);
  add_poles(SortedEigenvalues(loop.A));
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
  const std::size_t G = grid.size();
  std::vector<Complex> L(G);
  for (std::size_t i = 0; i < G; ++i) L[i] = fr.At(grid[i]);
  auto finite = [](Complex v) { return std::isfinite(v.real()) && std::isfinite(v.imag()); };

  // Gain crossings: log|L| changes sign.
  auto log_mag = [&](double w) { return std::log(std::abs(fr.At(w))); };
  for (std::size_t i = 0; i + 1 < G; ++i) {
    if (!finite(L[i]) || !finite(L[i + 1])) continue;
    const double a = std::log(std::abs(L[i])), b = std::log(std::abs(L[i + 1]));
    if (a == 0.0 || (a < 0) != (b < 0)) {
      const double w = a == 0.0 ? grid[i] : Bisect(log_mag, grid[i], grid[i + 1]);
      r.gain_crossings.push_back({w, WrapDegrees(180.0 + std::arg(fr.At(w)) * 180.0 / kPi)});
    }
  }
  // Phase crossings: Im L changes sign where Re L < 0; the end points where L is real.
  auto imag = [&](double w) { return fr.At(w).imag(); };
  for (std::size_t i = 0; i + 1 < G; ++i) {
    if (!finite(L[i]) || !finite(L[i + 1])) continue;
    if ((L[i].imag() < 0) == (L[i + 1].imag() < 0) || L[i + 1].imag() == 0.0) continue;
    const double w = Bisect(imag, grid[i], grid[i + 1]);
    const Complex v = fr.At(w);
    if (!finite(v) || v.real() >= 0.0 || std::abs(v.imag()) > 1e-6 * std::abs(v)) continue;  // through a pole
    r.phase_crossings.push_back({w, 1.0 / std::abs(v)});
  }
  {
    const Complex at_nyq = fr.AtZ(Complex(-1.0, 0.0));
    if (finite(at_nyq) && at_nyq.real() < 0.0) r.phase_crossings.push_back({w_nyq, 1.0 / std::abs(at_nyq)});
    const Complex at_dc = fr.AtZ(Complex(1.0, 0.0));
    if (finite(at_dc) && std::abs(at_dc) < 1e12 && at_dc.real() < 0.0)
      r.phase_crossings.insert(r.phase_crossings.begin(), Crossing{0.0, 1.0 / std::abs(at_dc)});
  }

  r.gain_margin = kInf;
  r.gain_margin_frequency = kNaN;
  double best = kInf;
  for (const auto& c : r.phase_crossings)
    if (std::abs(std::log(c.margin)) < best) {
      best = std::abs(std::log(c.margin));
      r.gain_margin = c.margin;
      r.gain_margin_frequency = c.frequency;
    }
  r.phase_margin = kInf;
  r.phase_margin_frequency = kNaN;
  r.delay_margin = kInf;
  for (const auto& c : r.gain_crossings) {
    if (std::abs(c.margin) < std::abs(r.phase_margin)) {
      r.phase_margin = c.margin;
      r.phase_margin_frequency = c.frequency;
    }
    double pm = std::fmod(c.margin, 360.0);
    if (pm < 0) pm += 360.0;
    r.delay_margin = std::min(r.delay_margin, pm * kPi / 180.0 / c.frequency);
  }
  if (!r.closed_loop_stable) r.delay_margin = kNaN;
  r.delay_margin_samples = r.delay_margin / dt;

  // Peaks: grid maximum refined by golden section between its neighbours.
  auto peak = [&](const std::function<double(Complex)>& g, double* value, double* where) {
    std::size_t best_i = 0;
    double best_v = -1.0;
    for (std::size_t i = 0; i < G; ++i) {
      const double v = finite(L[i]) ? g(L[i]) : kInf;
      if (v > best_v) {
        best_v = v;
        best_i = i;
      }
    }
    double w = grid[best_i];
    if (std::isfinite(best_v) && best_i > 0 && best_i + 1 < G) {
      const double wr = GoldenMax([&](double x) { return g(fr.At(x)); }, grid[best_i - 1], grid[best_i + 1]);
      const double vr = g(fr.At(wr));
      if (vr > best_v) {
        best_v = vr;
        w = wr;
      }
    }
    *value = best_v;
    *where = w;
  };
  peak([](Complex l) { return 1.0 / std::abs(1.0 + l); }, &r.sensitivity_peak, &r.sensitivity_peak_frequency);
  peak([](Complex l) { return std::abs(l / (1.0 + l)); }, &r.complementary_peak, &r.complementary_peak_frequency);
  double sm = 0.0;
  peak([](Complex l) { return std::abs(1.0 / (1.0 + l) - 0.5); }, &sm, &r.disk_frequency);
  if (r.closed_loop_stable && sm > 0.0) {
    r.disk_alpha = 1.0 / sm;
    const double h = 0.5 * r.disk_alpha;
    r.disk_gain_low = (1.0 - h) / (1.0 + h);
    if (r.disk_gain_low < 0.0) r.disk_gain_low = 0.0;
    r.disk_gain_high = h < 1.0 ? (1.0 + h) / (1.0 - h) : kInf;
    r.disk_phase = 2.0 * std::atan(h) * 180.0 / kPi;
  } else {
    r.disk_alpha = r.disk_gain_low = r.disk_gain_high = r.disk_phase = kNaN;
    if (!r.closed_loop_stable) r.disk_frequency = kNaN;
  }
  if (!r.closed_loop_stable) {
    r.sensitivity_peak = r.complementary_peak = kNaN;
    r.sensitivity_peak_frequency = r.complementary_peak_frequency = kNaN;
  }
  return r;
}

}  // namespace uavmpc::analysis
