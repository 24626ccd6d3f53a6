#include "signals/signal.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace uavmpc::signals {
namespace {
bool Reached(double t, double t0) { return t >= t0 - 1e-9 * std::max(1.0, std::abs(t0)); }

/// Value of segment s at t ≥ s.time, starting from `start`.
double SegmentValue(const Segment& s, double start, double t) {
  const double dt = std::max(0.0, t - s.time);
  switch (s.kind) {
    case Segment::Kind::kStep:
      return s.value;
    case Segment::Kind::kRamp:
      return dt >= s.duration ? s.value : start + (s.value - start) * (dt / s.duration);
    case Segment::Kind::kExponential:
      return s.value + (start - s.value) * std::exp(-dt / s.tau);
  }
  return s.value;
}
}  // namespace

Signal::Signal(std::vector<SignalComponent> components) : components_(std::move(components)) {
  using K = SignalComponent::Kind;
  for (const auto& c : components_) {
    UAVMPC_DEMAND(std::isfinite(c.value) && std::isfinite(c.time), "signal values and times must be finite");
    std::vector<double> starts;
    switch (c.kind) {
      case K::kSequence:
      case K::kTable:
        UAVMPC_DEMAND(!c.times.empty() && c.times.size() == c.values.size(),
                      "a sequence or table needs as many values as times, and at least one");
        for (std::size_t i = 0; i < c.times.size(); ++i)
          UAVMPC_DEMAND(std::isfinite(c.times[i]) && std::isfinite(c.values[i]),
                        "signal values and times must be finite");
        for (std::size_t i = 1; i < c.times.size(); ++i)
          UAVMPC_DEMAND(c.times[i] > c.times[i - 1], "sequence and table times must be strictly increasing");
        break;
      case K::kRamp:
        UAVMPC_DEMAND(c.duration > 0, "a ramp's duration must be > 0");
        break;
      case K::kExponential:
        UAVMPC_DEMAND(c.tau > 0 && std::isfinite(c.tau), "an exponential's tau must be > 0");
        break;
      case K::kDoublet:
        UAVMPC_DEMAND(c.width > 0 && std::isfinite(c.width), "a doublet's width must be > 0");
        break;
      case K::kHeld:
        UAVMPC_DEMAND(c.width > 0 && std::isfinite(c.width) && !c.values.empty(),
                      "a held sequence needs a period > 0 and at least one value");
        break;
      case K::kSegments: {
        UAVMPC_DEMAND(!c.segments.empty(), "segments needs at least one segment");
        double v = c.value;
        for (std::size_t i = 0; i < c.segments.size(); ++i) {
          const auto& s = c.segments[i];
          UAVMPC_DEMAND(std::isfinite(s.time) && std::isfinite(s.value), "segment times and values must be finite");
          UAVMPC_DEMAND(i == 0 || s.time > c.segments[i - 1].time, "segment times must be strictly increasing");
          UAVMPC_DEMAND(s.kind != Segment::Kind::kRamp || (s.duration > 0 && std::isfinite(s.duration)),
                        "a ramp segment's duration must be > 0");
          UAVMPC_DEMAND(s.kind != Segment::Kind::kExponential || (s.tau > 0 && std::isfinite(s.tau)),
                        "an exponential segment's tau must be > 0");
          if (i > 0) v = SegmentValue(c.segments[i - 1], v, s.time);
          starts.push_back(v);
        }
        break;
      }
      default:
        break;
    }
    segment_starts_.push_back(std::move(starts));
  }
}

Signal Signal::Constant(double value) {
  SignalComponent c;
  c.kind = SignalComponent::Kind::kConstant;
  c.value = value;
  return Signal({c});
}

Signal Signal::Step(double time, double value) {
  SignalComponent c;
  c.kind = SignalComponent::Kind::kStep;
  c.time = time;
  c.value = value;
  return Signal({c});
}

double Signal::Evaluate(double t) const {
  double sum = 0.0;
  for (std::size_t idx = 0; idx < components_.size(); ++idx) {
    const auto& c = components_[idx];
    switch (c.kind) {
      case SignalComponent::Kind::kConstant:
        sum += c.value;
        break;
      case SignalComponent::Kind::kStep:
        if (Reached(t, c.time)) sum += c.value;
        break;
      case SignalComponent::Kind::kSequence: {
        double v = 0.0;
        for (std::size_t i = 0; i < c.times.size(); ++i) {
          if (Reached(t, c.times[i]))
            v = c.values[i];
          else
            break;
        }
        sum += v;
        break;
      }
      case SignalComponent::Kind::kRamp:
        if (t > c.time) sum += c.value * std::min(t - c.time, c.duration);
        break;
      case SignalComponent::Kind::kExponential:
        if (t > c.time) sum += c.value * -std::expm1(-(t - c.time) / c.tau);
        break;
      case SignalComponent::Kind::kDoublet:
        if (Reached(t, c.time) && !Reached(t, c.time + 2.0 * c.width))
          sum += Reached(t, c.time + c.width) ? -c.value : c.value;
        break;
      case SignalComponent::Kind::kSegments: {
        const auto& starts = segment_starts_[idx];
        double v = c.value;
        for (std::size_t i = c.segments.size(); i-- > 0;) {
          if (Reached(t, c.segments[i].time)) {
            v = SegmentValue(c.segments[i], starts[i], t);
            break;
          }
        }
        sum += v;
        break;
      }
      case SignalComponent::Kind::kHeld: {
        const double s = std::floor((t - c.time) / c.width + 1e-9);
        const double last = static_cast<double>(c.values.size() - 1);
        sum += c.value * c.values[static_cast<std::size_t>(std::min(std::max(s, 0.0), last))];
        break;
      }
      case SignalComponent::Kind::kTable: {
        const auto& ts = c.times;
        const auto& vs = c.values;
        if (t <= ts.front())
          sum += vs.front();
        else if (t >= ts.back())
          sum += vs.back();
        else {
          const auto it = std::upper_bound(ts.begin(), ts.end(), t);
          const std::size_t j = static_cast<std::size_t>(it - ts.begin());  // ts[j-1] <= t < ts[j]
          const double f = (t - ts[j - 1]) / (ts[j] - ts[j - 1]);
          sum += vs[j - 1] + f * (vs[j] - vs[j - 1]);
        }
        break;
      }
    }
  }
  return sum;
}

const char* ToString(SignalComponent::Kind kind) {
  switch (kind) {
    case SignalComponent::Kind::kConstant:
      return "constant";
    case SignalComponent::Kind::kStep:
      return "step";
    case SignalComponent::Kind::kSequence:
      return "sequence";
    case SignalComponent::Kind::kRamp:
      return "ramp";
    case SignalComponent::Kind::kExponential:
      return "exponential";
    case SignalComponent::Kind::kDoublet:
      return "doublet";
    case SignalComponent::Kind::kSegments:
      return "segments";
    case SignalComponent::Kind::kTable:
      return "table";
    case SignalComponent::Kind::kHeld:
      return "held";
  }
  return "?";
}

const char* ToString(Segment::Kind kind) {
  switch (kind) {
    case Segment::Kind::kStep:
      return "step";
    case Segment::Kind::kRamp:
      return "ramp";
    case Segment::Kind::kExponential:
      return "exponential";
  }
  return "?";
}

}  // namespace uavmpc::signals
