#include "guidance/l1.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace uavmpc::guidance {

namespace {
constexpr double kSinCaptureAngle = 0.7071;  // sin 45°, ArduPilot's clip of sin η1
constexpr double kIntegratorWindow = 5.0 * kPi / 180.0;
constexpr double kIntegratorLimit = 0.1;  // [rad]

/// η from the ground velocity v to the direction d (unit): atan2(v × d, v·d), + when d is clockwise of v.
double AngleTo(const Vec2& v, const Vec2& d) { return std::atan2(Cross(v, d), v.dot(d)); }
}  // namespace

L1Guidance::L1Guidance(const L1Parameters& parameters) : parameters_(parameters) {
  UAVMPC_DEMAND(parameters_.period > 0.0,
                "the L1 period must be positive (got " + std::to_string(parameters_.period) + ")");
  UAVMPC_DEMAND(parameters_.damping > 0.0,
                "the L1 damping must be positive (got " + std::to_string(parameters_.damping) + ")");
  UAVMPC_DEMAND(parameters_.xtrack_i_gain >= 0.0, "the cross-track integrator gain must not be negative (got " +
                                                      std::to_string(parameters_.xtrack_i_gain) + ")");
  UAVMPC_DEMAND(parameters_.max_bank > 0.0 && parameters_.max_bank < 0.5 * kPi,
                "the bank limit must be within (0, pi/2) rad (got " + std::to_string(parameters_.max_bank) + ")");
  UAVMPC_DEMAND(parameters_.gravity > 0.0, "gravity must be positive");
}

double L1Guidance::L1Distance(double ground_speed) const {
  return parameters_.damping * parameters_.period * ground_speed / kPi;
}

double L1Guidance::Bank(double lateral_acceleration) const {
  return std::clamp(std::atan(lateral_acceleration / parameters_.gravity), -parameters_.max_bank, parameters_.max_bank);
}

L1Command L1Guidance::Finish(L1Command command) const {
  command.bank = Bank(command.lateral_acceleration);
  return command;
}

L1Command L1Guidance::Update(const Vec2& position, const Vec2& ground_velocity, const TrackPoint& track, double dt) {
  if (track.kind == PathSegment::Kind::kLine) {
    return Line(position, ground_velocity, track.segment_start, track.segment_end, dt);
  }
  return Loiter(position, ground_velocity, track.centre, track.radius,
                track.curvature > 0.0 ? TurnDirection::kClockwise : TurnDirection::kCounterClockwise);
}

L1Command L1Guidance::Line(const Vec2& position, const Vec2& ground_velocity, const Vec2& a, const Vec2& b, double dt) {
  UAVMPC_DEMAND(dt >= 0.0, "the time step must not be negative (got " + std::to_string(dt) + ")");
  if (dt > 1.0) integrator_ = 0.0;  // not called for a long time: start again (as ArduPilot)
  dt = std::min(dt, 0.1);
  const double k_l1 = 4.0 * parameters_.damping * parameters_.damping;

  Vec2 ab = b - a;
  const double ab_length = ab.norm();
  if (ab_length < 1e-6) {
    ab = b - position;
    if (ab.norm() < 1e-6) ab = ground_velocity.norm() > 0.0 ? ground_velocity : Vec2(1.0, 0.0);
  }
  const Vec2 t = ab.normalized();

  // Ground velocity; below 0.1 m/s a small vector along the line (ArduPilot uses the heading).
  Vec2 v = ground_velocity;
  double speed = v.norm();
  if (speed < 0.1) {
    speed = 0.1;
    v = speed * t;
  }
  L1Command command;
  command.l1_distance = L1Distance(speed);
  const double l1 = command.l1_distance;

  const Vec2 a_air = position - a;
  const double cross_track = Cross(t, a_air);  // e_y, + right of the line
  const double distance_a = a_air.norm();
  const double along = a_air.dot(t);
  double eta = 0.0;
  double aim = 0.0;  // course from the aircraft to the reference point
  if (distance_a > l1 && along / std::max(distance_a, 1.0) < -0.7071) {
    const Vec2 to_a = -a_air / distance_a;
    eta = AngleTo(v, to_a);
    aim = CourseOf(to_a);
    command.mode = L1Mode::kToWaypoint;
  } else if (along > ab_length + 3.0 * speed) {
    const Vec2 to_b = (b - position).normalized();
    eta = AngleTo(v, to_b);
    aim = CourseOf(to_b);
    command.mode = L1Mode::kToWaypoint;
  } else {
    const double eta2 = AngleTo(v, t);
    double eta1 = std::asin(std::clamp(-cross_track / std::max(l1, 0.1), -kSinCaptureAngle, kSinCaptureAngle));
    if (parameters_.xtrack_i_gain <= 0.0) {
      integrator_ = 0.0;
    } else if (std::abs(eta1) < kIntegratorWindow) {
      integrator_ =
          std::clamp(integrator_ + eta1 * parameters_.xtrack_i_gain * dt, -kIntegratorLimit, kIntegratorLimit);
    }
    eta1 += integrator_;
    eta = eta1 + eta2;
    aim = CourseOf(t) + eta1;
    command.mode = L1Mode::kLine;
  }
  eta = std::clamp(eta, -0.5 * kPi, 0.5 * kPi);
  command.eta = eta;
  command.lateral_acceleration = k_l1 * speed * speed / l1 * std::sin(eta);
  command.reference_point = position + l1 * CourseVector(aim);
  return Finish(command);
}

L1Command L1Guidance::Loiter(const Vec2& position, const Vec2& ground_velocity, const Vec2& centre, double radius,
                             TurnDirection direction) const {
  UAVMPC_DEMAND(radius > 0.0, "the loiter radius must be positive (got " + std::to_string(radius) + ")");
  const double d = direction == TurnDirection::kClockwise ? 1.0 : -1.0;
  const double omega = 2.0 * kPi / parameters_.period;
  const double kx = omega * omega;
  const double kv = 2.0 * parameters_.damping * omega;
  const double k_l1 = 4.0 * parameters_.damping * parameters_.damping;
  const Vec2& v = ground_velocity;
  const double speed = std::max(v.norm(), 1.0);
  L1Command command;
  command.l1_distance = L1Distance(speed);
  const double l1 = command.l1_distance;

  const Vec2 a_air = position - centre;
  const double distance = a_air.norm();
  Vec2 u;  // unit vector from the centre to the aircraft
  if (distance > 0.1) {
    u = a_air / distance;
  } else if (v.norm() < 0.1) {
    u = Vec2(1.0, 0.0);  // ArduPilot uses the heading here; north is the deterministic stand-in
  } else {
    u = v.normalized();
  }

  // Capture: the L1 law aiming at the centre.
  const double cross_velocity = Cross(u, v);  // tangential velocity, + clockwise
  const double inbound_velocity = -v.dot(u);
  const double eta = std::clamp(std::atan2(cross_velocity, inbound_velocity), -0.5 * kPi, 0.5 * kPi);
  const double a_capture = k_l1 * speed * speed / l1 * std::sin(eta);

  // Circle: PD on the radial error plus the centripetal acceleration.
  const double radial_error = distance - radius;
  const double radial_velocity = -inbound_velocity;
  double a_pd = radial_error * kx + radial_velocity * kv;
  const double tangential = cross_velocity * d;
  if (inbound_velocity < 0.0 && tangential < 0.0) a_pd = std::max(a_pd, 0.0);
  const double a_centripetal = tangential * tangential / std::max(0.5 * radius, radius + radial_error);
  const double a_circle = d * (a_pd + a_centripetal);

  if (radial_error > 0.0 && d * a_capture < d * a_circle) {
    command.lateral_acceleration = a_capture;
    command.eta = eta;
    command.mode = L1Mode::kLoiterCapture;
    command.reference_point = position - l1 * u;
  } else {
    command.lateral_acceleration = a_circle;
    command.eta = 0.0;
    command.mode = L1Mode::kLoiterCircle;
    // The point of the circle a chord L1 ahead of the aircraft's radial projection.
    const double half_angle = std::asin(std::min(1.0, l1 / (2.0 * radius)));
    command.reference_point = centre + radius * CourseVector(CourseOf(u) + d * 2.0 * half_angle);
  }
  return Finish(command);
}

}  // namespace uavmpc::guidance
