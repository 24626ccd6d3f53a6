#pragma once
/// Private to lib/batch (tune and report): the loop-margin metrics `margins.*` (batch/tune.hpp) of the
/// `linear` block of an analyze report (io/src/report_json.hpp, AnalyzeScenarioJson).
#include <nlohmann/json.hpp>

#include "batch/table.hpp"

namespace uavmpc::batch {

/// The per-loop margin metrics: name, JSON path in the loop object, whether larger is worse.
struct MarginField {
  const char* name;
  const char* key;
  const char* subkey;
  bool peak;
};
inline constexpr MarginField kMarginFields[] = {
    {"gain_margin_db", "gain_margin_db", nullptr, false},
    {"phase_margin_deg", "phase_margin_deg", nullptr, false},
    {"delay_margin_s", "delay_margin_s", nullptr, false},
    {"disk_gain_margin_db", "disk_margin", "gain_high_db", false},
    {"disk_phase_margin_deg", "disk_margin", "phase_deg", false},
    {"sensitivity_peak_db", "sensitivity_peak_db", nullptr, true},
    {"complementary_sensitivity_peak", "complementary_sensitivity_peak", nullptr, true},
};

Kpis MarginMetrics(const nlohmann::json& linear);

}  // namespace uavmpc::batch
