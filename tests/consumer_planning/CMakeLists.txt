# A downstream planner that links only riskplan::ppddl and riskplan::mdp: with COMPONENTS planning
# it must configure where OctoMap, FCL, OMPL and Bullet cannot be found (run_consumer_planning.cmake
# disables their find_package calls).
cmake_minimum_required(VERSION 3.20)
project(riskplan_consumer_planning LANGUAGES CXX)
find_package(riskplan 0.1 REQUIRED COMPONENTS planning)
foreach(t riskplan::mapping riskplan::motion riskplan::sim)
  if(TARGET ${t})
    message(FATAL_ERROR "find_package(riskplan COMPONENTS planning) defined ${t}")
  endif()
endforeach()
add_executable(consumer_planning main.cpp)
target_link_libraries(consumer_planning PRIVATE riskplan::ppddl riskplan::mdp)
