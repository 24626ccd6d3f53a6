#pragma once
/// Private to lib/batch (tune and report): the loop-margin metrics `margins.*` (batch/tune.hpp) of the
/// `linear` block of an analyze report (io/src/report_json.hpp, AnalyzeScenarioJson).
#include <nlohmann/json.hpp>

#include "batch/table.hpp"

namespace uavmpc::batch {

Kpis MarginMetrics(const nlohmann::json& linear);

}  // namespace uavmpc::batch
