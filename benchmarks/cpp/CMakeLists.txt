# C++ benchmark drivers (built with -DRISKPLAN_BUILD_BENCHMARKS=ON).
add_executable(solver_bench solver_bench.cpp)
target_link_libraries(solver_bench PRIVATE riskplan::ppddl riskplan::mdp)
target_compile_definitions(solver_bench PRIVATE RISKPLAN_DATA_DIR="${RISKPLAN_DATA_DIR}")

add_executable(search_bench search_bench.cpp)
target_link_libraries(search_bench PRIVATE riskplan::ppddl riskplan::mdp)
target_compile_definitions(search_bench PRIVATE RISKPLAN_DATA_DIR="${RISKPLAN_DATA_DIR}")

add_executable(sim_driver sim_driver.cpp)
target_link_libraries(sim_driver PRIVATE riskplan::sim)
