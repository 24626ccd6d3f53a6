#include "guidance/kinematics.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"

namespace uavmpc::guidance {

namespace {
void CheckFlight(double airspeed, double bank, const char* function) {
  if (!(airspeed > 0.0) || !std::isfinite(airspeed)) {
    throw InvalidArgument(std::string(function) + ": the airspeed must be positive (got " + std::to_string(airspeed) +
                          ")");
  }
  if (!(std::abs(bank) < 0.5 * kPi)) {
    throw InvalidArgument(std::string(function) + ": the bank angle must be within (-pi/2, pi/2) (got " +
                          std::to_string(bank) + ")");
  }
}
}  // namespace

double WrapPi(double angle) {
  constexpr double kTwoPi = 2.0 * kPi;
  double a = std::fmod(angle, kTwoPi);  // (−2π, 2π)
  if (a > kPi) a -= kTwoPi;
  if (a <= -kPi) a += kTwoPi;
  return a;
}

double CourseOf(const Vec2& v) { return (v.x() == 0.0 && v.y() == 0.0) ? 0.0 : std::atan2(v.y(), v.x()); }

Eigen::Vector3d CoordinatedTurnRates(double heading, double airspeed, double bank, const Vec2& wind, double gravity) {
  CheckFlight(airspeed, bank, __func__);
  return {airspeed * std::cos(heading) + wind.x(), airspeed * std::sin(heading) + wind.y(),
          gravity / airspeed * std::tan(bank)};
}

double TurnRate(double airspeed, double bank, double gravity) {
  CheckFlight(airspeed, bank, __func__);
  return gravity / airspeed * std::tan(bank);
}

double TurnRadius(double airspeed, double bank, double gravity) {
  CheckFlight(airspeed, bank, __func__);
  const double t = std::abs(std::tan(bank));
  return t == 0.0 ? std::numeric_limits<double>::infinity() : airspeed * airspeed / (gravity * t);
}

double TurnPeriod(double airspeed, double bank, double gravity) {
  CheckFlight(airspeed, bank, __func__);
  const double t = std::abs(std::tan(bank));
  return t == 0.0 ? std::numeric_limits<double>::infinity() : 2.0 * kPi * airspeed / (gravity * t);
}

double BankForCurvature(double airspeed, double curvature, double gravity) {
  CheckFlight(airspeed, 0.0, __func__);
  return std::atan(airspeed * airspeed * curvature / gravity);
}

double MinimumTurnRadius(double airspeed, double max_bank, double gravity) {
  CheckFlight(airspeed, max_bank, __func__);
  UAVMPC_DEMAND(max_bank > 0.0, "the bank limit must be positive (got " + std::to_string(max_bank) + ")");
  return airspeed * airspeed / (gravity * std::tan(max_bank));
}

PathFrameWind WindInPathFrame(const Vec2& wind, double path_course) {
  return {wind.dot(CourseVector(path_course)), wind.dot(RightNormal(path_course))};
}

PathErrorRates PathErrorDynamics(double cross_track, double heading_error, double airspeed, double bank,
                                 double curvature, const PathFrameWind& wind, double gravity) {
  CheckFlight(airspeed, bank, __func__);
  const double d = 1.0 - curvature * cross_track;
  UAVMPC_DEMAND(d > 0.0, "the aircraft is at or beyond the path's centre of curvature (1 - kappa e_y = " +
                             std::to_string(d) + ")");
  const double along = airspeed * std::cos(heading_error) + wind.along;
  PathErrorRates rates;
  rates.along_track = along / d;
  rates.cross_track = airspeed * std::sin(heading_error) + wind.right;
  rates.heading_error = gravity / airspeed * std::tan(bank) - curvature * along / d;
  return rates;
}

PathErrorOperatingPoint SteadyPathFlight(double airspeed, double curvature, const PathFrameWind& wind, double gravity) {
  CheckFlight(airspeed, 0.0, __func__);
  UAVMPC_DEMAND(std::abs(wind.right) < airspeed, "the cross wind " + std::to_string(wind.right) +
                                                     " m/s is not below the airspeed: no steady crab angle");
  PathErrorOperatingPoint point;
  point.curvature = curvature;
  point.wind = wind;
  point.heading_error = -std::asin(wind.right / airspeed);
  const double along = airspeed * std::cos(point.heading_error) + wind.along;
  point.bank = std::atan(airspeed * curvature * along / gravity);
  return point;
}

PathErrorLinearisation LinearisePathError(const PathErrorOperatingPoint& point, double airspeed, double gravity) {
  const PathErrorRates f = PathErrorDynamics(point.cross_track, point.heading_error, airspeed, point.bank,
                                             point.curvature, point.wind, gravity);
  const double k = point.curvature;
  const double d = 1.0 - k * point.cross_track;
  const double u = airspeed * std::cos(point.heading_error) + point.wind.along;
  const double cb = std::cos(point.bank);
  PathErrorLinearisation lin;
  lin.A << 0.0, airspeed * std::cos(point.heading_error),  //
      -k * k * u / (d * d), k * airspeed * std::sin(point.heading_error) / d;
  lin.B << 0.0, gravity / (airspeed * cb * cb);
  lin.E << 0.0, -u / (d * d);
  const Eigen::Vector2d x(point.cross_track, point.heading_error);
  lin.c = Eigen::Vector2d(f.cross_track, f.heading_error) - lin.A * x - lin.B * point.bank - lin.E * k;
  return lin;
}

}  // namespace uavmpc::guidance
