#include "sim/trace_layout.hpp"

namespace uavmpc::sim {
namespace {

/// Appends prefix + name for every name; returns the block's first column.
Index Append(std::vector<std::string>& columns, const char* prefix, const std::vector<std::string>& names) {
  const Index first = static_cast<Index>(columns.size());
  for (const auto& n : names) columns.push_back(prefix + n);
  return first;
}

}  // namespace

TraceLayout::TraceLayout(const SignalNames& names, const std::vector<std::string>& estimated_states,
                         const std::vector<std::string>& recorded_names,
                         const std::vector<std::vector<std::string>>& hook_columns) {
  t = Append(columns, "", {"t"});
  r = Append(columns, "r_", names.outputs);
  y = Append(columns, "y_", names.outputs);
  u = Append(columns, "u_", names.inputs);
  du = Append(columns, "du_", names.inputs);
  d = Append(columns, "d_", names.disturbances);
  qp_status = Append(columns, "", {"qp_status"});
  qp_iterations = Append(columns, "", {"qp_iterations"});
  qp_active = Append(columns, "", {"qp_active"});
  if (names.measured_outputs) ym = Append(columns, "ym_", names.outputs);
  if (names.applied_inputs) ua = Append(columns, "ua_", names.inputs);
  if (names.model_predictions) yhat = Append(columns, "yhat_", names.outputs);
  if (names.targets) target = Append(columns, "target_", names.outputs);
  if (!estimated_states.empty()) {
    x = Append(columns, "x_", estimated_states);
    xhat = Append(columns, "xhat_", estimated_states);
  }
  recorded = Append(columns, "", recorded_names);
  for (const auto& h : hook_columns) hooks.push_back(Append(columns, "", h));
}

}  // namespace uavmpc::sim
