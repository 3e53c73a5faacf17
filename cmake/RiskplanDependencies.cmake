# Third-party dependencies, found once and exposed as imported targets only.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
# Boost's header-only libraries (target Boost::headers; Debian libboost-dev): Boost.Math in
# riskplan::mdp's sources. Boost 1.70+ installs its CMake config (CMake 3.30+ has no FindBoost).
find_package(Boost 1.70 REQUIRED CONFIG)
# The rest serve riskplan::mapping, riskplan::motion and riskplan::sim only, which a planning-only
# build (RISKPLAN_PLANNING_ONLY) leaves out.
if(RISKPLAN_PLANNING_ONLY)
  return()
endif()
# OctoMap 1.9.7 (targets octomap, octomath) and its dynamicEDT3D (target dynamicedt3d), Debian
# liboctomap-dev libdynamicedt3d-dev; both export plain imported targets from their config files.
find_package(octomap 1.9 REQUIRED CONFIG)
find_package(dynamicEDT3D 1.9 REQUIRED CONFIG)
# nlohmann-json 3.11 (Debian nlohmann-json3-dev, header only): the JSON artifacts of riskplan::mapping
# and riskplan::motion (roadmap.json, trajectories), linked privately by both.
find_package(nlohmann_json 3.11 REQUIRED CONFIG)
# riskplan::motion: FCL 0.7 (target fcl, built with OctoMap support) and OMPL 1.5 (Debian's config
# gives variables only; RiskplanOMPL.cmake wraps them in the imported target riskplan_deps::ompl).
find_package(fcl 0.7 REQUIRED CONFIG)
include(${CMAKE_CURRENT_LIST_DIR}/RiskplanOMPL.cmake)
# riskplan::sim: double-precision Bullet (Debian libbullet-dev, pkg-config bullet-float64), wrapped by
# RiskplanBullet.cmake in the imported target riskplan_deps::bullet (private: no public header
# includes Bullet).
include(${CMAKE_CURRENT_LIST_DIR}/RiskplanBullet.cmake)
