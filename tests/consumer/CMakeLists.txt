# A downstream project, as onboard software would be: it finds the installed riskplan package
# and links riskplan::ppddl, riskplan::motion (whose FCL and OMPL must come along) and riskplan::sim
# (whose double-precision Bullet must come along).
cmake_minimum_required(VERSION 3.20)
project(riskplan_consumer LANGUAGES CXX)
find_package(riskplan 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE riskplan::ppddl riskplan::motion riskplan::sim)
