find_package(GTest REQUIRED)
include(GoogleTest)
# One test executable per module: tests/cpp/<module>/*.cpp
foreach(module mdp ppddl)
  file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(_tests)
    add_executable(test_${module} ${_tests})
    target_link_libraries(test_${module} PRIVATE riskplan::${module} GTest::gtest GTest::gtest_main)
    target_compile_definitions(test_${module} PRIVATE
      RISKPLAN_SHARED_DATA_DIR="${RISKPLAN_SHARED_DATA_DIR}"
      RISKPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${module})
  endif()
endforeach()
