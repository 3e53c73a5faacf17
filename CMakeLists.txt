cmake_minimum_required(VERSION 3.20)
project(riskplan VERSION 0.1.0 DESCRIPTION "Risk-averse mission planning and plan assessment for AUVs" LANGUAGES CXX)

option(RISKPLAN_BUILD_TESTS "Build the GoogleTest suite and the install consumer test" OFF)
option(RISKPLAN_BUILD_PYTHON "Build the riskplan._core Python extension" OFF)
option(RISKPLAN_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(RISKPLAN_BUILD_BENCHMARKS "Build the C++ benchmark drivers" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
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
add_subdirectory(cpp/mapping)
add_subdirectory(cpp/motion)
add_subdirectory(cpp/sim)

if(RISKPLAN_BUILD_PYTHON)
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
# riskplan::sim.
install(EXPORT riskplanTargets NAMESPACE riskplan:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/riskplan COMPONENT dev)
configure_package_config_file(cmake/riskplanConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/riskplanConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/riskplan)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/riskplanConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/riskplanConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/riskplanConfigVersion.cmake
              cmake/RiskplanOMPL.cmake cmake/RiskplanBullet.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/riskplan COMPONENT dev)
