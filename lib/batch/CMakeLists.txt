# Batch work on top of single runs: sweeps, collection, comparison, plots (uavmpc sweep, collect,
# compare, plot, report). Depends on io (RunScenario, CSV, summary) and scenario (loader, --set).
find_package(Threads REQUIRED)
add_library(uavmpc_batch grid.cpp table.cpp sweep.cpp montecarlo.cpp compare.cpp plot.cpp tune.cpp report.cpp)
target_link_libraries(uavmpc_batch PUBLIC uavmpc_io uavmpc_scenario
                      PRIVATE nlohmann_json::nlohmann_json uavmpc_dep_fmt Threads::Threads uavmpc_dep_yaml)
uavmpc_unity_batches(uavmpc_batch 4)

# The search of `uavmpc tune` (RunTune, batch/tune.hpp) and the NLopt wrapper (batch/optimize.hpp):
# the only code that needs NLopt, a shared-only library in Debian. Apart so that the static-PIE
# `uavmpc` (apps/uavmpc/CMakeLists.txt) links without it and leaves `tune` to uavmpc-tune.
add_library(uavmpc_tune optimize.cpp tune_search.cpp)
target_link_libraries(uavmpc_tune PUBLIC uavmpc_batch
                      PRIVATE nlohmann_json::nlohmann_json uavmpc_dep_fmt NLopt::nlopt uavmpc_dep_yaml)
