#include "control/path/path_mpc_controller.hpp"
#include "core/constants.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"
#include "guidance/kinematics.hpp"
#include "models/discretize.hpp"

namespace uavmpc::control {
namespace {
constexpr double kCurvatureTolerance = 1e-9;  // [1/m]: segments whose |κ| differ less share a design
double Sigma(guidance::PassSide side) { return side == guidance::PassSide::kRight ? 1.0 : -1.0; }
}  // namespace

/// One design: the model linearised about |κ̄| and everything of the QP that does not depend on the
/// measurement. Row order of M: [u rows][state rows][keep-out rows (region-major)].
struct PathMpcController::Mode {
  double curvature = 0.0;  // |κ̄|
  double bank = 0.0;       // φ̄ = atan(V² |κ̄| / g)
  models::DiscreteLti zoh;
  mpc::Design d;
  Matrix Gw;                   // nz × Np: disturbance part of the linear term
  Matrix T0;                   // nu × nz: the first move
  Matrix xs_Fx, xs_Fw;         // state rows: free response on x (rows × n) and on ΔW (rows × Np)
  std::vector<int> xs_state;   // the x_m index of each state row (its current value is added)
  Matrix ko_Fx, ko_Fw;         // e_y at the keep-out samples (|J| × n, |J| × Np)
  Matrix ko_Fz;                // |J| × nz
  Matrix sh_Fx, sh_Fw, sh_Fz;  // e_y one sample later (the next step's linearisation points)
  Matrix M;
  Vector lb, ub, row_lo, row_hi;
  int n_u_rows = 0, n_x_rows = 0, n_ko_rows = 0;
  std::vector<int> u_row_input;
  std::unique_ptr<qp::DualActiveSetSolver> solver;
};

PathMpcController::PathMpcController(const models::ContinuousLti& lateral, guidance::Path path,
                                     PathMpcSettings settings, guidance::TrackerOptions tracker)
    : settings_(std::move(settings)), lateral_(lateral), tracker_(std::move(path), tracker) {
  auto& s = settings_;
  nl_ = static_cast<int>(lateral.num_states());
  nu_ = static_cast<int>(lateral.num_inputs());
  UAVMPC_DEMAND(nl_ >= 1 && nu_ >= 1, "the lateral model needs states and inputs");
  UAVMPC_DEMAND(std::isfinite(s.sample_period) && s.sample_period > 0, "the sample period must be > 0");
  UAVMPC_DEMAND(std::isfinite(s.airspeed) && s.airspeed > 0, "the airspeed must be > 0");
  UAVMPC_DEMAND(s.bank_state >= 0 && s.bank_state < nl_, "bank_state must index a state of the lateral model");
  UAVMPC_DEMAND(s.roll_rate_state >= -1 && s.roll_rate_state < nl_, "roll_rate_state must be -1 or a state index");
  UAVMPC_DEMAND(s.sideslip_state >= -1 && s.sideslip_state < nl_, "sideslip_state must be -1 or a state index");
  UAVMPC_DEMAND(s.design.laguerre_pole.empty(), "the path MPC takes classical or blocked moves, not Laguerre");
  UAVMPC_DEMAND(s.max_bank >= 0 && s.max_bank < guidance::kPi / 2, "max_bank must lie in [0, pi/2)");
  UAVMPC_DEMAND(s.max_roll_rate >= 0, "max_roll_rate must be >= 0");
  UAVMPC_DEMAND(s.max_roll_rate == 0 || s.roll_rate_state >= 0, "a roll-rate limit needs roll_rate_state");
  UAVMPC_DEMAND(s.cross_track_weight > 0 && s.heading_weight >= 0 && s.sideslip_weight >= 0,
                "the output weights must be >= 0 (cross-track > 0)");
  UAVMPC_DEMAND(s.state_penalty > 0 && s.state_quadratic_penalty > 0 && s.keep_out_penalty > 0 &&
                    s.keep_out_quadratic_penalty > 0,
                "the slack penalties must be > 0");
  nm_ = nl_ + 2;
  ny_ = s.sideslip_state >= 0 ? 3 : 2;
  n_ = nm_ + ny_;
  Np_ = s.design.prediction_horizon;
  UAVMPC_DEMAND(Np_ >= 2, "the prediction horizon must be >= 2");
  if (s.u_min.size() == 0) s.u_min = Vector::Constant(nu_, -kInf);
  if (s.u_max.size() == 0) s.u_max = Vector::Constant(nu_, kInf);
  if (s.rate_max.size() == 0) s.rate_max = Vector::Constant(nu_, kInf);
  if (s.input_move_weight.size() == 0) s.input_move_weight = Vector::Ones(nu_);
  if (s.initial_input.size() == 0) s.initial_input = Vector::Zero(nu_);
  UAVMPC_DEMAND(s.u_min.size() == nu_ && s.u_max.size() == nu_ && s.rate_max.size() == nu_ &&
                    s.input_move_weight.size() == nu_ && s.initial_input.size() == nu_,
                "input limits, rates, weights and the initial input need one entry per input");
  UAVMPC_DEMAND((s.u_min.array() <= s.u_max.array()).all(), "every input min must not exceed its max");
  UAVMPC_DEMAND((s.rate_max.array() > 0).all(), "the input rate limits must be > 0");
  if (s.design.move_weight.size() == 0) s.design.move_weight = s.input_move_weight;
  if (s.design.Q.size() == 0) {
    s.design.Q = Matrix::Zero(n_, n_);
    s.design.Q(nm_, nm_) = s.cross_track_weight;
    s.design.Q(nm_ + 1, nm_ + 1) = s.heading_weight;
    if (ny_ == 3) s.design.Q(nm_ + 2, nm_ + 2) = s.sideslip_weight;
  }
  // Sample sets.
  x_samples_ = s.state_samples;
  if (x_samples_.empty()) {
    for (int j = 1; j <= std::min(5, Np_); ++j) x_samples_.push_back(j);
    for (int j = 10; j <= std::min(50, Np_); j += 5) x_samples_.push_back(j);
    for (int j = 60; j <= Np_; j += 10) x_samples_.push_back(j);
  }
  ko_samples_ = s.keep_out_samples;
  if (ko_samples_.empty())
    for (int j = 5; j <= Np_; j += 10) ko_samples_.push_back(j);
  for (auto* set : {&x_samples_, &ko_samples_}) {
    std::sort(set->begin(), set->end());
    set->erase(std::unique(set->begin(), set->end()), set->end());
    UAVMPC_DEMAND(set->empty() || (set->front() >= 1 && set->back() <= Np_), "constraint samples must lie in [1, Np]");
  }
  if (s.max_bank > 0) {
    x_states_.push_back(s.bank_state);
    x_lo_.push_back(-s.max_bank);
    x_hi_.push_back(s.max_bank);
  }
  if (s.max_roll_rate > 0) {
    x_states_.push_back(s.roll_rate_state);
    x_lo_.push_back(-s.max_roll_rate);
    x_hi_.push_back(s.max_roll_rate);
  }
  if (x_states_.empty()) x_samples_.clear();
  for (const auto& intruder : s.intruders)
    UAVMPC_DEMAND(intruder.radius() + s.intruder_margin > 0, "every intruder needs a zone radius (or a margin) > 0");
  UAVMPC_DEMAND(s.intruder_margin >= 0, "the intruder margin must be >= 0");
  n_regions_ = static_cast<int>(s.regions.size() + s.intruders.size());
  if (n_regions_ == 0) ko_samples_.clear();
  UAVMPC_DEMAND(n_regions_ == 0 || !ko_samples_.empty(), "keep-out regions need keep-out samples (Np >= 5 or a list)");
  for (const auto& region : s.regions) {
    side_.push_back(guidance::PassSideFor(tracker_.path(), region));
    double extent = region.radius();
    for (const auto& v : region.vertices()) extent = std::max(extent, (v - region.centre()).norm());
    extent_.push_back(extent + region.margin());
  }
  for (const auto& intruder : s.intruders) {
    side_.push_back(guidance::PassSide::kRight);
    extent_.push_back(intruder.radius() + s.intruder_margin);
  }
  latched_.assign(s.intruders.size(), 0);

  // One design per distinct |κ| of the path (straight: 0).
  std::vector<double> curvatures{0.0};
  for (const auto& seg : tracker_.path().segments()) {
    const double k = std::abs(seg.curvature());
    bool known = false;
    for (const double c : curvatures) known = known || std::abs(c - k) <= kCurvatureTolerance;
    if (!known) curvatures.push_back(k);
  }
  for (const double k : curvatures) {
    modes_.push_back(std::make_unique<Mode>());
    BuildMode(*modes_.back(), k);
  }
  nv_ = static_cast<int>(modes_.front()->M.cols());

  const int nJ = static_cast<int>(ko_samples_.size());
  state_ = Vector::Zero(nl_ + 3);
  xm_ = Vector::Zero(nm_);
  xm_prev_ = Vector::Zero(nm_);
  x_ = Vector::Zero(n_);
  f_ = Vector::Zero(nv_);
  const int nz = nz_;
  int col = nz;
  if (!x_states_.empty()) {
    f_(col++) = s.state_penalty;
    f_(col++) = s.state_penalty;
  }
  for (int r = 0; r < n_regions_; ++r) {
    f_(col++) = s.keep_out_penalty;
    f_(col++) = s.keep_out_penalty;
  }
  lbA_ = Vector::Zero(modes_.front()->M.rows());
  ubA_ = lbA_;
  du_ = Vector::Zero(nu_);
  u_prev_ = s.initial_input;
  u_ = u_prev_;
  z_ = Vector::Zero(nv_);
  dw_ = Vector::Zero(Np_);
  dw_index_.assign(static_cast<std::size_t>(Np_), 0);
  ey_prev_ = Vector::Zero(nJ);
  shift_ = Vector::Zero(std::max<Index>(nJ, 1));
  path_points_ = Eigen::Matrix2Xd::Zero(2, nJ);
  path_normals_ = Eigen::Matrix2Xd::Zero(2, nJ);
  predicted_ = Eigen::Matrix2Xd::Zero(2, nJ);
  pos_prev_ = Vector::Zero(2);
}

PathMpcController::~PathMpcController() = default;

void PathMpcController::BuildMode(Mode& m, double curvature) {
  const auto& s = settings_;
  const double V = s.airspeed, g = s.gravity;
  m.curvature = curvature;
  // Linearisation about steady flight on the arc (guidance::SteadyPathFlight, LinearisePathError).
  const guidance::PathErrorOperatingPoint op = guidance::SteadyPathFlight(V, curvature, {}, g);
  const guidance::PathErrorLinearisation lin = guidance::LinearisePathError(op, V, g);
  m.bank = op.bank;
  // Continuous model, states x_m = [x_l; e_y; e_ψ], inputs [u; w] (w = φ_ff, the last column).
  const int nl = nl_, nm = nm_, nu = nu_;
  Matrix A = Matrix::Zero(nm, nm), B = Matrix::Zero(nm, nu + 1), C = Matrix::Zero(ny_, nm);
  A.topLeftCorner(nl, nl) = lateral_.A();
  B.topLeftCorner(nl, nu) = lateral_.B();
  A.block(nl, nl, 2, 2) = lin.A;
  A(nl, s.bank_state) = lin.B(0);
  A(nl + 1, s.bank_state) = lin.B(1);
  B(nl, nu) = -lin.B(0);
  B(nl + 1, nu) = -lin.B(1);  // ė_ψ ≈ … + b (φ − w)
  C(0, nl) = 1.0;
  C(1, nl + 1) = 1.0;
  if (ny_ == 3) C(2, s.sideslip_state) = 1.0;
  const models::DiscreteLti ext =
      models::DiscretizeZoh(models::ContinuousLti(A, B, C, Matrix::Zero(ny_, nu + 1)), s.sample_period);
  m.zoh.Phi = ext.Phi;
  m.zoh.Gamma = ext.Gamma.leftCols(nu);
  m.zoh.C = C;
  m.zoh.D = Matrix::Zero(ny_, nu);
  m.zoh.time_step = s.sample_period;
  const Vector gamma_w = ext.Gamma.col(nu);
  // Wang's design (H, G_x, S_j) on the control inputs.
  m.d = mpc::DesignMpc(m.zoh, s.design);
  const auto& d = m.d;
  nz_ = d.nz;
  const int n = n_, nz = d.nz, Np = Np_;
  Vector E(n);
  E.head(nm) = gamma_w;
  E.tail(ny_) = C * gamma_w;
  const Matrix& Aa = d.model.A;
  m.T0 = d.T.topRows(nu);

  const int nJ = static_cast<int>(ko_samples_.size());
  const int nxs = static_cast<int>(x_states_.size());
  const int n_x_rows = static_cast<int>(x_samples_.size()) * nxs;
  m.Gw = Matrix::Zero(nz, Np);
  m.xs_Fx = Matrix::Zero(n_x_rows, n);
  m.xs_Fw = Matrix::Zero(n_x_rows, Np);
  Matrix xs_Fz = Matrix::Zero(n_x_rows, nz);
  m.xs_state.assign(static_cast<std::size_t>(n_x_rows), 0);
  m.ko_Fx = Matrix::Zero(nJ, n);
  m.ko_Fz = Matrix::Zero(nJ, nz);
  m.ko_Fw = Matrix::Zero(nJ, Np);
  m.sh_Fx = m.ko_Fx;
  m.sh_Fz = m.ko_Fz;
  m.sh_Fw = m.ko_Fw;
  Matrix Aj = Matrix::Identity(n, n), Psi = Matrix::Zero(n, Np);
  Matrix cumA = Matrix::Zero(n, n), cumS = Matrix::Zero(n, nz), cumPsi = Matrix::Zero(n, Np);
  double aj = 1.0;  // α^j
  std::size_t xi = 0;
  for (int j = 1; j <= Np; ++j) {
    aj *= d.alpha;
    Aj = (Aa * Aj).eval();
    Psi = (Aa * Psi).eval();
    Psi.col(j - 1) += E;                                          // Ψ_j = A Ψ_{j−1} + E e_{j−1}ᵀ
    const Matrix Su = aj * d.S[static_cast<std::size_t>(j - 1)];  // unscaled S_j
    m.Gw.noalias() += (d.S[static_cast<std::size_t>(j - 1)].transpose() * d.Q_tilde) * (Psi / aj);
    cumA += Aj;
    cumS += Su;
    cumPsi += Psi;
    if (xi < x_samples_.size() && x_samples_[xi] == j) {
      for (int q = 0; q < nxs; ++q) {
        const int row = static_cast<int>(xi) * nxs + q, st = x_states_[static_cast<std::size_t>(q)];
        m.xs_Fx.row(row) = cumA.row(st);
        xs_Fz.row(row) = cumS.row(st);
        m.xs_Fw.row(row) = cumPsi.row(st);
        m.xs_state[static_cast<std::size_t>(row)] = st;
      }
      ++xi;
    }
    for (int q = 0; q < nJ; ++q) {  // e_y = output 0 = augmented state nm
      const int jq = ko_samples_[static_cast<std::size_t>(q)];
      if (jq == j) {
        m.ko_Fx.row(q) = Aj.row(nm);
        m.ko_Fz.row(q) = Su.row(nm);
        m.ko_Fw.row(q) = Psi.row(nm);
      }
      if (std::min(jq + 1, Np) == j) {
        m.sh_Fx.row(q) = Aj.row(nm);
        m.sh_Fz.row(q) = Su.row(nm);
        m.sh_Fw.row(q) = Psi.row(nm);
      }
    }
  }

  // Decision vector [z; ε_x⁺; ε_x⁻; (ε_r⁺; ε_r⁻) per region].
  const int n_xslack = nxs > 0 ? 2 : 0;
  const int nv = nz + n_xslack + 2 * n_regions_;
  m.lb = Vector::Constant(nv, -kInf);
  m.ub = Vector::Constant(nv, kInf);
  m.lb.tail(nv - nz).setZero();
  // Δu limits: simple bounds on the blocked moves, Δu(k+s_b) = α^{s_b} z_b.
  for (int b = 0; b < d.Nc; ++b) {
    const double a = std::pow(d.alpha, d.move_samples[static_cast<std::size_t>(b)]);
    for (int i = 0; i < nu; ++i) {
      const double lim = s.rate_max(i) * s.sample_period / a;
      if (std::isfinite(lim)) {
        m.lb(b * nu + i) = -lim;
        m.ub(b * nu + i) = lim;
      }
    }
  }
  std::vector<RowVector> rows;
  std::vector<double> lo, hi;
  // u rows: u(k+s_b) = u(k−1) + Σ_{b'≤b} α^{s_b'} z_b' (Wang §2.4).
  for (int i = 0; i < nu; ++i) {
    if (!std::isfinite(s.u_min(i)) && !std::isfinite(s.u_max(i))) continue;
    RowVector cum = RowVector::Zero(nv);
    for (int b = 0; b < d.Nc; ++b) {
      cum(b * nu + i) = std::pow(d.alpha, d.move_samples[static_cast<std::size_t>(b)]);
      rows.push_back(cum);
      lo.push_back(s.u_min(i));
      hi.push_back(s.u_max(i));
      m.u_row_input.push_back(i);
    }
  }
  m.n_u_rows = static_cast<int>(rows.size());
  // State rows, soft: x(k+j) + ε⁺ − ε⁻ ∈ [lo, hi].
  for (int r = 0; r < n_x_rows; ++r) {
    RowVector row = RowVector::Zero(nv);
    row.head(nz) = xs_Fz.row(r);
    row(nz) = 1.0;
    row(nz + 1) = -1.0;
    rows.push_back(row);
    lo.push_back(x_lo_[static_cast<std::size_t>(r % nxs)]);
    hi.push_back(x_hi_[static_cast<std::size_t>(r % nxs)]);
  }
  m.n_x_rows = n_x_rows;
  // Keep-out rows: e_y(k+j) + ε_r⁺ − ε_r⁻, bounds set every step.
  for (int reg = 0; reg < n_regions_; ++reg)
    for (int q = 0; q < nJ; ++q) {
      RowVector row = RowVector::Zero(nv);
      row.head(nz) = m.ko_Fz.row(q);
      row(nz + n_xslack + 2 * reg) = 1.0;
      row(nz + n_xslack + 2 * reg + 1) = -1.0;
      rows.push_back(row);
      lo.push_back(-kInf);
      hi.push_back(kInf);
    }
  m.n_ko_rows = n_regions_ * nJ;
  m.M.resize(static_cast<Index>(rows.size()), nv);
  for (std::size_t r = 0; r < rows.size(); ++r) m.M.row(static_cast<Index>(r)) = rows[r];
  m.row_lo = Eigen::Map<const Vector>(lo.data(), static_cast<Index>(lo.size()));
  m.row_hi = Eigen::Map<const Vector>(hi.data(), static_cast<Index>(hi.size()));
  Matrix H = Matrix::Zero(nv, nv);
  H.topLeftCorner(nz, nz) = d.H;
  for (int c = nz; c < nz + n_xslack; ++c) H(c, c) = s.state_quadratic_penalty;
  for (int c = nz + n_xslack; c < nv; ++c) H(c, c) = s.keep_out_quadratic_penalty;
  m.solver = std::make_unique<qp::DualActiveSetSolver>(H, m.M, m.lb, m.ub, s.qp);
}

double PathMpcController::design_curvature(int design) const {
  return modes_.at(static_cast<std::size_t>(design))->curvature;
}
const mpc::Design& PathMpcController::design(int design) const {
  return modes_.at(static_cast<std::size_t>(design))->d;
}
int PathMpcController::num_constraint_rows() const { return static_cast<int>(modes_.front()->M.rows()); }

void PathMpcController::ObservePlantState(const Eigen::Ref<const Vector>& state) {
  UAVMPC_DEMAND(state.size() == nl_ + 3, "the path MPC needs the state [lateral states; north; east; psi]");
  state_ = state;
  have_state_ = true;
}

void PathMpcController::Preview(double s0, double ds) {
  // w(k+i) = φ_ff(κ(s0 + i ds)), i = 0 … Np−1, walking the segments forward (no search per sample);
  // stores the nonzero Δw(k+i) = w(k+i) − w(k+i−1), with w(k−1) = w_prev_.
  const guidance::Path& path = tracker_.path();
  const auto& segs = path.segments();
  const double L = path.length(), V = settings_.airspeed, g = settings_.gravity;
  const int nseg = static_cast<int>(segs.size());
  double base = 0.0;  // the lap's start (closed paths)
  if (path.closed()) base = std::floor(s0 / L) * L;
  int seg = path.SegmentAt(s0);
  bool beyond = !path.closed() && s0 >= L;
  double seg_end = base + segs[static_cast<std::size_t>(seg)].s_start + segs[static_cast<std::size_t>(seg)].length;
  double kappa_seg = segs[static_cast<std::size_t>(seg)].curvature();
  double w_seg = std::atan(V * V * kappa_seg / g);
  double w_last = w_prev_;
  dw_count_ = 0;
  // w is constant between segment boundaries: jump from one boundary crossing to the next sample
  // past the following one (O(segments in the horizon), not O(Np)).
  int i = 0;
  while (i < Np_) {
    const double s = s0 + i * ds;
    double w = 0.0;
    int next = Np_;
    if (!path.closed() && s < 0.0) {
      next = static_cast<int>(std::ceil(-s0 / ds));  // before the start: the first leg extended straight
    } else {
      while (!beyond && s >= seg_end) {
        if (++seg == nseg) {
          if (path.closed()) {
            seg = 0;
            base += L;
          } else {
            beyond = true;
            break;
          }
        }
        const auto& sg = segs[static_cast<std::size_t>(seg)];
        seg_end = base + sg.s_start + sg.length;
        kappa_seg = sg.curvature();
        w_seg = std::atan(V * V * kappa_seg / g);
      }
      w = beyond ? 0.0 : w_seg;
      if (!beyond) next = static_cast<int>(std::min<double>(Np_, std::ceil((seg_end - s0) / ds)));
    }
    if (i == 0 && first_) w_last = w;
    if (i == 0) w_prev_next_ = w;
    const double delta = w - w_last;
    if (delta != 0.0) {
      dw_index_[static_cast<std::size_t>(dw_count_)] = i;
      dw_(dw_count_++) = delta;
    }
    w_last = w;
    i = std::max(next, i + 1);
  }
  // The path at the keep-out samples.
  for (std::size_t q = 0; q < ko_samples_.size(); ++q) {
    const guidance::PathPoint pp = path.PointAt(s0 + ko_samples_[q] * ds);
    path_points_.col(static_cast<Index>(q)) = pp.position;
    path_normals_.col(static_cast<Index>(q)) = guidance::RightNormal(pp.course);
  }
}

guidance::PassSide PathMpcController::IntruderSide(int i, double t) {
  const auto& intruder = settings_.intruders[static_cast<std::size_t>(i)];
  const double R = intruder.radius() + settings_.intruder_margin, dt = settings_.sample_period;
  double best = kInf;
  Index qbest = 0;
  for (Index q = 0; q < path_points_.cols(); ++q) {
    const double dist =
        (path_points_.col(q) - intruder.PositionAt(t + ko_samples_[static_cast<std::size_t>(q)] * dt)).norm();
    if (dist < best) {
      best = dist;
      qbest = q;
    }
  }
  const std::size_t idx = settings_.regions.size() + static_cast<std::size_t>(i);
  const bool conflict = best < R;
  if (latched_[static_cast<std::size_t>(i)] && conflict) return side_[idx];
  // The rule: the intruder's offset from the path one zone-crossing time after its closest approach
  // to the aircraft's nominal motion along the path (head-on: 0 → right; crossing: behind it).
  const double tstar = t + ko_samples_[static_cast<std::size_t>(qbest)] * dt;
  const double speed = intruder.VelocityAt(tstar).norm();
  const double tau = speed > 1e-9 ? 2.0 * R / speed : 0.0;
  const guidance::Vec2 q = intruder.PositionAt(tstar + tau);
  const double offset = (q - path_points_.col(qbest)).dot(path_normals_.col(qbest));
  latched_[static_cast<std::size_t>(i)] = conflict ? 1 : 0;
  return guidance::PassSideForOffset(offset);
}

void PathMpcController::KeepOutBounds(const Mode& m, Index first_row) {
  const auto& s = settings_;
  const int nJ = static_cast<int>(ko_samples_.size());
  const double t = s.start_time + static_cast<double>(k_) * s.sample_period;
  // e_y free + disturbance response at the keep-out samples.
  shift_.head(nJ).noalias() = m.ko_Fx * x_;
  for (int c = 0; c < dw_count_; ++c) shift_.head(nJ) += m.ko_Fw.col(dw_index_[static_cast<std::size_t>(c)]) * dw_(c);
  const int n_static = static_cast<int>(s.regions.size());
  for (int r = 0; r < n_regions_; ++r) {
    if (r >= n_static) side_[static_cast<std::size_t>(r)] = IntruderSide(r - n_static, t);
    const double sigma = Sigma(side_[static_cast<std::size_t>(r)]);
    // A region out of reach over the horizon (closing at most at V + its own speed): no rows.
    const guidance::Vec2 now(state_(nl_), state_(nl_ + 1));
    const double horizon = Np_ * s.sample_period, extent = extent_[static_cast<std::size_t>(r)];
    const bool far =
        r < n_static
            ? s.regions[static_cast<std::size_t>(r)].SignedDistance(now) > s.airspeed * horizon + 1.0
            : (s.intruders[static_cast<std::size_t>(r - n_static)].PositionAt(t) - now).norm() - extent >
                  (s.airspeed + s.intruders[static_cast<std::size_t>(r - n_static)].VelocityAt(t).norm()) * horizon +
                      1.0;
    if (far) {
      const Index first = first_row + static_cast<Index>(r) * nJ;
      lbA_.segment(first, nJ).setConstant(-kInf);
      ubA_.segment(first, nJ).setConstant(kInf);
      continue;
    }
    for (int q = 0; q < nJ; ++q) {
      const Index row = first_row + static_cast<Index>(r) * nJ + q;
      const guidance::Vec2 P = path_points_.col(q), nR = path_normals_.col(q);
      // A static region by reference; an intruder's zone at t_k + jΔt in the scratch disc (no copy of
      // a polygon's vertices, no allocation).
      if (r >= n_static) {
        const auto& intruder = s.intruders[static_cast<std::size_t>(r - n_static)];
        zone_ = guidance::KeepOutRegion::Disc(
            intruder.PositionAt(t + ko_samples_[static_cast<std::size_t>(q)] * s.sample_period), intruder.radius(),
            s.intruder_margin);
      }
      const guidance::KeepOutRegion& region = r < n_static ? s.regions[static_cast<std::size_t>(r)] : zone_;
      const guidance::Vec2 c = region.centre();
      guidance::Vec2 pbar = P + ey_prev_(q) * nR;
      // The previous prediction outside the region: its tangent half-plane (SCP). Inside, or beside
      // the region (along-track overlap) on the wrong side: the half-plane supporting the region on
      // the pass side, normal ≈ σ n_R (the side rule).
      const bool beside = std::abs((P - c).dot(guidance::Vec2(nR(1), -nR(0)))) <= extent;
      if (region.SignedDistance(pbar) <= 0.0 || (beside && sigma * (pbar - c).dot(nR) <= 0.0))
        pbar = c + sigma * (extent + 1.0) * nR;
      const guidance::HalfPlane hp = region.SupportingHalfPlane(pbar);
      const double cn = hp.normal.dot(nR);
      if (sigma * cn < s.min_normal) {
        lbA_(row) = -kInf;
        ubA_(row) = kInf;
        continue;
      }
      const double bound = (hp.offset - hp.normal.dot(P)) / cn - shift_(q);
      lbA_(row) = sigma > 0 ? bound : -kInf;
      ubA_(row) = sigma > 0 ? kInf : bound;
    }
  }
}

const Vector& PathMpcController::Step(const Eigen::Ref<const Vector>&, const Eigen::Ref<const Matrix>&,
                                      const Eigen::Ref<const Vector>&) {
  UAVMPC_DEMAND(have_state_, "the path MPC needs ObservePlantState before every Step");
  const auto& s = settings_;
  const double V = s.airspeed, g = s.gravity, dt = s.sample_period;
  const int nl = nl_;
  const guidance::Vec2 pos(state_(nl), state_(nl + 1));
  const double psi = state_(nl + 2);
  const guidance::TrackPoint& tp = tracker_.Update(pos);
  xm_.head(nl) = state_.head(nl);
  xm_(nl) = tp.cross_track;
  xm_(nl + 1) = guidance::WrapPi(psi - tp.course);
  if (first_) {
    // Δx_m(0) from the model's rates at the initial state (the motion over one sample).
    x_.head(nl).noalias() = lateral_.A() * xm_.head(nl);
    x_.head(nl).noalias() += lateral_.B() * u_prev_;
    xm_prev_.head(nl) = xm_.head(nl) - dt * x_.head(nl);
    xm_prev_(nl) = xm_(nl) - dt * V * std::sin(xm_(nl + 1));
    xm_prev_(nl + 1) = xm_(nl + 1) - dt * (g / V * std::tan(xm_(s.bank_state)) - V * tp.curvature);
  } else if (tp.segment != segment_prev_) {
    // A new segment: the previous errors relative to it, so that Δx_m is the motion only.
    const guidance::SegmentProjection proj = tracker_.path().Project(tp.segment, pos_prev_);
    xm_prev_(nl) = proj.cross_track;
    xm_prev_(nl + 1) = guidance::WrapPi(psi_prev_ - proj.course);
  }
  // The design of the active segment.
  const double kabs = std::abs(tp.curvature);
  for (std::size_t i = 0; i < modes_.size(); ++i)
    if (std::abs(modes_[i]->curvature - kabs) <= kCurvatureTolerance) mode_ = static_cast<int>(i);
  Mode& m = *modes_[static_cast<std::size_t>(mode_)];
  const auto& d = m.d;
  const int nm = nm_, nz = nz_;
  // Augmented state [Δx_m; y] (Wang §1.2).
  x_.head(nm) = xm_ - xm_prev_;
  x_(nm - 1) = guidance::WrapPi(x_(nm - 1));
  x_(nm) = xm_(nl);
  x_(nm + 1) = xm_(nl + 1);
  if (ny_ == 3) x_(nm + 2) = xm_(s.sideslip_state);
  if (first_) ey_prev_.setConstant(xm_(nl));
  // Along-track progress over the horizon and the curvature preview.
  const double denom = std::max(1.0 - tp.curvature * xm_(nl), 0.1);
  const double sdot = std::max(V * std::cos(xm_(nl + 1)) / denom, 0.1 * V);  // ≥ 0.1 V: the preview runs forward
  Preview(tp.s, sdot * dt);
  // Linear term f = G_x x + G_w ΔW (+ the slack penalties, fixed).
  f_.head(nz).noalias() = d.Gx * x_;
  for (int c = 0; c < dw_count_; ++c) f_.head(nz) += m.Gw.col(dw_index_[static_cast<std::size_t>(c)]) * dw_(c);
  // Row bounds: u rows, state rows, keep-out rows.
  for (int r = 0; r < m.n_u_rows; ++r) {
    const double up = u_prev_(m.u_row_input[static_cast<std::size_t>(r)]);
    lbA_(r) = m.row_lo(r) - up;
    ubA_(r) = m.row_hi(r) - up;
  }
  if (m.n_x_rows > 0) {
    auto lo = lbA_.segment(m.n_u_rows, m.n_x_rows);
    auto hi = ubA_.segment(m.n_u_rows, m.n_x_rows);
    // The predicted state = x_m(k) + free response + disturbance response + row·z.
    lo.noalias() = m.xs_Fx * x_;
    for (int c = 0; c < dw_count_; ++c) lo += m.xs_Fw.col(dw_index_[static_cast<std::size_t>(c)]) * dw_(c);
    for (int r = 0; r < m.n_x_rows; ++r) lo(r) = -(lo(r) + xm_(m.xs_state[static_cast<std::size_t>(r)]));
    hi = lo + m.row_hi.segment(m.n_u_rows, m.n_x_rows);
    lo += m.row_lo.segment(m.n_u_rows, m.n_x_rows);
  }
  if (m.n_ko_rows > 0) KeepOutBounds(m, m.n_u_rows + m.n_x_rows);
  // Solve.
  info_ = StepInfo{};
  const qp::QpStatus status = m.solver->Solve(f_, lbA_, ubA_);
  info_.iterations = m.solver->iterations();
  info_.active = m.solver->num_active();
  if (status == qp::QpStatus::kSolved) {
    info_.status = StepStatus::kSolved;
    z_ = m.solver->solution();
    du_.noalias() = m.T0 * z_.head(nz);
  } else {
    info_.status = status == qp::QpStatus::kInfeasible ? StepStatus::kInfeasible : StepStatus::kMaxIterations;
    info_.fallback = true;
    du_.setZero();
    m.solver->ResetWarmStart();
  }
  ko_slack_ = 0.0;
  x_slack_ = 0.0;
  if (!info_.fallback) {
    const int nxs = m.n_x_rows > 0 ? 2 : 0;
    for (int c = nz; c < nz + nxs; ++c) x_slack_ += z_(c);
    for (int c = nz + nxs; c < nv_; ++c) ko_slack_ += z_(c);
  }
  info_.slack = ko_slack_ + x_slack_;
  u_ = u_prev_ + du_;
  // Predictions for the plots and the next step's linearisation points (one sample later).
  const int nJ = static_cast<int>(ko_samples_.size());
  if (nJ > 0) {
    if (!info_.fallback) {
      for (int q = 0; q < nJ; ++q) {
        double ey = m.ko_Fz.row(q).dot(z_.head(nz)) + shift_(q);
        predicted_.col(q) = path_points_.col(q) + ey * path_normals_.col(q);
      }
      ey_prev_.noalias() = m.sh_Fx * x_;
      ey_prev_.noalias() += m.sh_Fz * z_.head(nz);
      for (int c = 0; c < dw_count_; ++c) ey_prev_ += m.sh_Fw.col(dw_index_[static_cast<std::size_t>(c)]) * dw_(c);
    } else {
      ey_prev_.setConstant(xm_(nl));
    }
  }
  // Shift the controller's memory.
  xm_prev_ = xm_;
  pos_prev_ = pos;
  psi_prev_ = psi;
  w_prev_ = w_prev_next_;
  segment_prev_ = tp.segment;
  u_prev_ = u_;
  first_ = false;
  ++k_;
  return u_;
}

}  // namespace uavmpc::control
