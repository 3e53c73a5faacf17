find_package(GTest REQUIRED)
include(GoogleTest)
# One test executable per module: tests/cpp/<module>/*.cpp
foreach(module mdp ppddl)
  file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(_tests)
    add_executable(test_${module} ${_tests})
    target_link_libraries(test_${module} PRIVATE riskplan::${module} GTest::gtest GTest::gtest_main)
    target_compile_definitions(test_${module} PRIVATE
      RISKPLAN_DATA_DIR="${RISKPLAN_DATA_DIR}"
      RISKPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${module} TIMEOUT 300)
  endif()
endforeach()
# The search tests take PPDDL-ground models (the paper's seed problems) as fixtures
# (tests/cpp/mdp/ppddl_fixture.hpp); riskplan::mdp itself does not depend on riskplan::ppddl.
target_link_libraries(test_mdp PRIVATE riskplan::ppddl)

# The install works for a downstream find_package(riskplan) project.
add_test(NAME install_consumer COMMAND ${CMAKE_COMMAND}
  -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DGENERATOR=${CMAKE_GENERATOR}
  -P ${PROJECT_SOURCE_DIR}/tests/consumer/run_consumer.cmake)
set_tests_properties(install_consumer PROPERTIES LABELS install TIMEOUT 600)
# The same consumer against a shared build of every module (BUILD_SHARED_LIBS=ON).
add_test(NAME install_consumer_shared COMMAND ${CMAKE_COMMAND}
  -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DGENERATOR=${CMAKE_GENERATOR} -DSHARED=ON
  -P ${PROJECT_SOURCE_DIR}/tests/consumer/run_consumer.cmake)
set_tests_properties(install_consumer_shared PROPERTIES LABELS install TIMEOUT 1200)
# find_package(riskplan COMPONENTS planning) links riskplan::ppddl + riskplan::mdp where OctoMap, FCL,
# OMPL and Bullet cannot be found: from this (static) build, and from a shared planning-only build.
foreach(shared OFF ON)
  if(shared)
    set(_name install_consumer_planning_shared)
  else()
    set(_name install_consumer_planning)
  endif()
  add_test(NAME ${_name} COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DGENERATOR=${CMAKE_GENERATOR} -DSHARED=${shared}
    -P ${PROJECT_SOURCE_DIR}/tests/consumer/run_consumer_planning.cmake)
  set_tests_properties(${_name} PROPERTIES LABELS install TIMEOUT 900)
endforeach()
# Both install the same build tree; run them one at a time.
set_tests_properties(install_consumer install_consumer_planning PROPERTIES RESOURCE_LOCK riskplan_install)

# riskplan::mapping; the save/load tests also run OctoMap's own tools (Debian octomap-tools).
file(GLOB _mapping_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mapping/*.cpp)
find_program(RISKPLAN_OCTOMAP_CONVERT convert_octree)
find_program(RISKPLAN_OCTOMAP_BT2VRML bt2vrml)
add_executable(test_mapping ${_mapping_tests})
target_link_libraries(test_mapping PRIVATE riskplan::mapping octomap nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(test_mapping PRIVATE
  RISKPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  RISKPLAN_OCTOMAP_CONVERT="$<$<BOOL:${RISKPLAN_OCTOMAP_CONVERT}>:${RISKPLAN_OCTOMAP_CONVERT}>"
  RISKPLAN_OCTOMAP_BT2VRML="$<$<BOOL:${RISKPLAN_OCTOMAP_BT2VRML}>:${RISKPLAN_OCTOMAP_BT2VRML}>")
gtest_discover_tests(test_mapping DISCOVERY_TIMEOUT 60 PROPERTIES LABELS mapping TIMEOUT 300)

# riskplan::motion; the independent collision checks use OctoMap directly.
file(GLOB _motion_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/motion/*.cpp)
add_executable(test_motion ${_motion_tests})
target_link_libraries(test_motion PRIVATE riskplan::motion octomap nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
gtest_discover_tests(test_motion DISCOVERY_TIMEOUT 60 PROPERTIES LABELS motion TIMEOUT 300)

# riskplan::sim: closed-form physics, the random processes, allocation, the monitor against an
# independent distance computation, determinism across thread counts.
file(GLOB _sim_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp)
add_executable(test_sim ${_sim_tests})
target_link_libraries(test_sim PRIVATE riskplan::sim GTest::gtest GTest::gtest_main)
gtest_discover_tests(test_sim DISCOVERY_TIMEOUT 60 PROPERTIES LABELS sim TIMEOUT 300)
