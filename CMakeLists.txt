cmake_minimum_required(VERSION 3.20)
project(riskplan VERSION 0.1.0 DESCRIPTION "Risk-averse mission planning and plan assessment for AUVs" LANGUAGES CXX)

option(RISKPLAN_BUILD_TESTS "Build the GoogleTest suite and the install consumer test" OFF)
option(RISKPLAN_BUILD_PYTHON "Build the riskplan._core Python extension" OFF)
option(RISKPLAN_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(RISKPLAN_BUILD_BENCHMARKS "Build the C++ benchmark drivers" OFF)
option(RISKPLAN_PLANNING_ONLY "Build only the planning component (riskplan::mdp, riskplan::ppddl), which needs none of OctoMap, FCL, OMPL or Bullet" OFF)
# BUILD_SHARED_LIBS=ON builds the modules as shared libraries instead of the default static ones.
option(BUILD_SHARED_LIBS "Build the riskplan modules as shared libraries" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Installed shared modules find each other (riskplan_motion needs riskplan_mapping, ...) in their own
# directory; the build tree keeps CMake's absolute build RPATH.
set(CMAKE_INSTALL_RPATH "$ORIGIN")
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(RiskplanDependencies)
include(RiskplanModule)

add_subdirectory(cpp/mdp)
add_subdirectory(cpp/ppddl)
if(NOT RISKPLAN_PLANNING_ONLY)
  add_subdirectory(cpp/mapping)
  add_subdirectory(cpp/motion)
  add_subdirectory(cpp/sim)
elseif(RISKPLAN_BUILD_PYTHON OR RISKPLAN_BUILD_TESTS OR RISKPLAN_BUILD_FUZZ OR RISKPLAN_BUILD_BENCHMARKS)
  message(FATAL_ERROR "RISKPLAN_PLANNING_ONLY=ON builds the libraries riskplan::mdp and riskplan::ppddl only: "
                      "turn RISKPLAN_BUILD_PYTHON, RISKPLAN_BUILD_TESTS, RISKPLAN_BUILD_FUZZ and RISKPLAN_BUILD_BENCHMARKS off")
endif()

if(RISKPLAN_BUILD_PYTHON)
  # The extension carries the modules inside it (the wheel installs no libriskplan_*.so).
  if(BUILD_SHARED_LIBS)
    message(FATAL_ERROR "RISKPLAN_BUILD_PYTHON=ON links the static modules into riskplan._core: configure with BUILD_SHARED_LIBS=OFF")
  endif()
  add_subdirectory(cpp/bindings)
endif()
set(RISKPLAN_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data" CACHE PATH "The test and benchmark data (data/ in the repository)")
if(RISKPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()
if(RISKPLAN_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(RISKPLAN_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks/cpp)
endif()

# The installed CMake package: find_package(riskplan) gives riskplan::mdp, riskplan::ppddl, riskplan::mapping, riskplan::motion,
# riskplan::sim; find_package(riskplan COMPONENTS planning) only riskplan::mdp and riskplan::ppddl (see
# riskplanConfig.cmake.in). Each module's targets file is installed by riskplan_add_module.
configure_package_config_file(cmake/riskplanConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/riskplanConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/riskplan)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/riskplanConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/riskplanConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/riskplanConfigVersion.cmake
              cmake/RiskplanOMPL.cmake cmake/RiskplanBullet.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/riskplan COMPONENT dev)
