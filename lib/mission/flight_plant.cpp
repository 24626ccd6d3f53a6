#include "mission/flight_plant.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/error.hpp"
#include "models/discretize.hpp"

namespace uavmpc::mission {

namespace {

/// FlightPlant::MakeStepPropagator: x = [x_lat (nl); n; e; ψ].
class FlightPropagator final : public sim::StepPropagator {
 public:
  FlightPropagator(const FlightPlant& plant, double max_step)
      : plant_(plant),
        zoh_(plant.lateral_model()),
        nl_(plant.lateral_model().num_states()),
        max_step_(max_step > 0.0 ? max_step : FlightPlant::kDefaultZohStep),
        half_(nl_),
        end_(nl_) {}

  void Advance(double, double h, const Eigen::Ref<const Vector>& w, Eigen::Ref<Vector> x) override {
    const FlightParameters& p = plant_.parameters();
    const double V = p.airspeed, gv = p.gravity / p.airspeed;
    const long m = std::max(1L, static_cast<long>(std::ceil(h / max_step_ - 1e-9)));
    const double s = h / static_cast<double>(m);
    const models::DiscreteLti& full = zoh_.At(s);
    const models::DiscreteLti& half = zoh_.At(0.5 * s);
    double turn0 = gv * std::tan(plant_.Bank(x, w));
    for (long i = 0; i < m; ++i) {
      half_.noalias() = half.Phi * x.head(nl_);  // the exact lateral solution at t0 + s/2 and t0 + s
      half_.noalias() += half.Gamma * w;
      end_.noalias() = full.Phi * x.head(nl_);
      end_.noalias() += full.Gamma * w;
      x.head(nl_) = half_;
      const double turn_half = gv * std::tan(plant_.Bank(x, w));
      x.head(nl_) = end_;
      const double turn1 = gv * std::tan(plant_.Bank(x, w));
      // RK4 on ψ̇ = ω(t), ṅ = V cos ψ + w_N, ė = V sin ψ + w_E with ω(t) = (g/V) tan φ(t) known.
      const double psi0 = x(nl_ + 2);
      const double psi2 = psi0 + 0.5 * s * turn0, psi3 = psi0 + 0.5 * s * turn_half, psi4 = psi0 + s * turn_half;
      x(nl_) += s / 6.0 * V * (std::cos(psi0) + 2.0 * std::cos(psi2) + 2.0 * std::cos(psi3) + std::cos(psi4)) +
                s * p.wind_north;
      x(nl_ + 1) += s / 6.0 * V * (std::sin(psi0) + 2.0 * std::sin(psi2) + 2.0 * std::sin(psi3) + std::sin(psi4)) +
                    s * p.wind_east;
      x(nl_ + 2) = psi0 + s / 6.0 * (turn0 + 4.0 * turn_half + turn1);
      turn0 = turn1;
    }
    steps_ += m;
  }
  long steps() const override { return steps_; }
  long exponentials() const override { return zoh_.computed(); }
  bool exact() const override { return false; }  // RK4 on the kinematics

 private:
  const FlightPlant& plant_;
  models::ZohCache zoh_;
  Index nl_;
  double max_step_;
  Vector half_, end_;  ///< x_lat(t0 + s/2), x_lat(t0 + s)
  long steps_ = 0;
};

}  // namespace

FlightPlant::FlightPlant(models::ContinuousLti lateral, Index num_control_inputs, BankSource bank,
                         const FlightParameters& parameters)
    : lateral_(std::move(lateral)),
      nl_(lateral_.num_states()),
      nu_(num_control_inputs),
      bank_(bank),
      parameters_(parameters) {
  if (!(parameters_.airspeed > 0.0) || !std::isfinite(parameters_.airspeed))
    throw InvalidArgument("the airspeed must be > 0 and finite");
  if (!std::isfinite(parameters_.wind_north) || !std::isfinite(parameters_.wind_east))
    throw InvalidArgument("the wind must be finite");
  if (!(parameters_.gravity > 0.0)) throw InvalidArgument("gravity must be > 0");
  if (nu_ < 0 || nu_ > lateral_.num_inputs()) throw InvalidArgument("bad number of control inputs");
  bank_row_x_ = Vector::Zero(nl_);
  bank_row_w_ = Vector::Zero(lateral_.num_inputs());
  if (bank_.kind == BankSource::Kind::kState) {
    if (bank_.index < 0 || bank_.index >= nl_) throw InvalidArgument("the bank state index is out of range");
    bank_row_x_(bank_.index) = bank_.scale;
  } else {
    if (bank_.index < 0 || bank_.index >= lateral_.num_outputs())
      throw InvalidArgument("the bank output index is out of range");
    bank_row_x_ = bank_.scale * lateral_.C().row(bank_.index).transpose();
    bank_row_w_ = bank_.scale * lateral_.D().row(bank_.index).transpose();
  }
}

double FlightPlant::Bank(const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& w) const {
  return bank_row_x_.dot(x.head(nl_)) + bank_row_w_.dot(w);
}

void FlightPlant::Derivative(double, const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& w,
                             Eigen::Ref<Vector> xdot) const {
  const auto& p = parameters_;
  xdot.head(nl_).noalias() = lateral_.A() * x.head(nl_);
  xdot.head(nl_).noalias() += lateral_.B() * w;
  const double psi = x(nl_ + 2);
  xdot(nl_) = p.airspeed * std::cos(psi) + p.wind_north;
  xdot(nl_ + 1) = p.airspeed * std::sin(psi) + p.wind_east;
  xdot(nl_ + 2) = p.gravity / p.airspeed * std::tan(Bank(x, w));
}

void FlightPlant::Output(double, const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& w,
                         Eigen::Ref<Vector> y) const {
  y.noalias() = lateral_.C() * x.head(nl_);
  y.noalias() += lateral_.D() * w;
}

void FlightPlant::Jacobian(double, const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& w,
                           Eigen::Ref<Matrix> dfdx, Eigen::Ref<Matrix> dfdw) const {
  const auto& p = parameters_;
  dfdx.topLeftCorner(nl_, nl_) = lateral_.A();
  dfdw.topRows(nl_) = lateral_.B();
  const double psi = x(nl_ + 2);
  dfdx(nl_, nl_ + 2) = -p.airspeed * std::sin(psi);
  dfdx(nl_ + 1, nl_ + 2) = p.airspeed * std::cos(psi);
  const double c = std::cos(Bank(x, w));
  const double sigma = p.gravity / p.airspeed / (c * c);  // d/dφ (g/V) tan φ = (g/V) sec² φ
  dfdx.row(nl_ + 2).head(nl_) = sigma * bank_row_x_.transpose();
  dfdw.row(nl_ + 2) = sigma * bank_row_w_.transpose();
}

std::unique_ptr<sim::StepPropagator> FlightPlant::MakeStepPropagator(double max_step) const {
  return std::make_unique<FlightPropagator>(*this, max_step);
}

void FlightPlant::Record(double, const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>&,
                         Eigen::Ref<Vector> out) const {
  const auto& p = parameters_;
  const double psi = x(nl_ + 2);
  out(0) = x(nl_);
  out(1) = x(nl_ + 1);
  out(2) = psi;
  out(3) = std::atan2(p.airspeed * std::sin(psi) + p.wind_east, p.airspeed * std::cos(psi) + p.wind_north);
}

}  // namespace uavmpc::mission
