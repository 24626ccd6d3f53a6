# Batch work on top of single runs: sweeps, collection, comparison, plots (uavmpc sweep, collect,
# compare, plot, tune). Depends on io (RunScenario, CSV, summary) and scenario (loader, --set).
find_package(Threads REQUIRED)
add_library(uavmpc_batch grid.cpp table.cpp sweep.cpp montecarlo.cpp compare.cpp plot.cpp optimize.cpp tune.cpp report.cpp)
target_link_libraries(uavmpc_batch PUBLIC uavmpc_io uavmpc_scenario
                      PRIVATE nlohmann_json::nlohmann_json uavmpc_dep_fmt Threads::Threads NLopt::nlopt uavmpc_dep_yaml)
uavmpc_unity_batches(uavmpc_batch 4)
