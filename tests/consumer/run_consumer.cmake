# ctest driver: install the built riskplan (component dev) into a prefix, configure and build
# tests/consumer against it with find_package, and run it.
foreach(v BUILD_DIR SOURCE_DIR GENERATOR)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "run_consumer.cmake: ${v} not set")
  endif()
endforeach()
set(prefix ${BUILD_DIR}/consumer/prefix)
set(cbuild ${BUILD_DIR}/consumer/build)
file(REMOVE_RECURSE ${prefix})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix} --component dev
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/consumer -B ${cbuild} -G ${GENERATOR}
                -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "configuring the consumer failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${cbuild} RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "building the consumer failed (${rc})")
endif()
# Risk-neutral optimum of the shipped tank-field problem, derived by hand: start->large tank 2.0,
# two inspections at 1.5/0.9 each, the quad passage 2 x (1.0 + 0.15 x 5): 2 + 10/3 + 3.5 = 53/6.
execute_process(COMMAND ${cbuild}/consumer
                ${SOURCE_DIR}/scenarios/planning/tank_field/domain.pddl
                ${SOURCE_DIR}/scenarios/planning/tank_field/problem.pddl 8.833333333333333
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "the consumer failed (${rc})")
endif()
