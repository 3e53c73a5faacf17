# ctest driver for the planning component: installs a riskplan build (component dev) into a
# prefix, then configures, builds and runs tests/consumer_planning against it with the find_package
# calls of OctoMap, dynamicEDT3D, nlohmann-json, FCL, OMPL and pkg-config (Bullet) disabled, so any
# dependency of the heavy modules that leaked into COMPONENTS planning fails the configure.
# SHARED=ON first configures and builds riskplan itself (planning only, BUILD_SHARED_LIBS=ON, the
# same packages disabled) in BUILD_DIR/consumer_shared and installs that instead of BUILD_DIR.
foreach(v BUILD_DIR SOURCE_DIR GENERATOR SHARED)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "run_consumer_planning.cmake: ${v} not set")
  endif()
endforeach()
set(disabled)
foreach(p octomap dynamicEDT3D nlohmann_json fcl ompl PkgConfig)
  list(APPEND disabled -DCMAKE_DISABLE_FIND_PACKAGE_${p}=ON)
endforeach()
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(rc)
    string(REPLACE ";" " " cmd "${ARGN}")
    message(FATAL_ERROR "failed (${rc}): ${cmd}")
  endif()
endfunction()

if(SHARED)
  set(work ${BUILD_DIR}/consumer_shared)
  set(installed ${work}/riskplan-build)
  set(launcher)
  if(DEFINED ENV{CMAKE_CXX_COMPILER_LAUNCHER})
    set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=$ENV{CMAKE_CXX_COMPILER_LAUNCHER})
  endif()
  run(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${installed} -G ${GENERATOR} -DCMAKE_BUILD_TYPE=Release
      -DBUILD_SHARED_LIBS=ON -DRISKPLAN_PLANNING_ONLY=ON ${launcher} ${disabled})
  run(${CMAKE_COMMAND} --build ${installed})
else()
  set(work ${BUILD_DIR}/consumer_planning)
  set(installed ${BUILD_DIR})
endif()
set(prefix ${work}/prefix)
set(cbuild ${work}/build)
file(REMOVE_RECURSE ${prefix} ${cbuild})
run(${CMAKE_COMMAND} --install ${installed} --prefix ${prefix} --component dev)
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/consumer_planning -B ${cbuild} -G ${GENERATOR}
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release ${disabled})
run(${CMAKE_COMMAND} --build ${cbuild})

file(GLOB libdirs LIST_DIRECTORIES true ${prefix}/lib*)
file(GLOB_RECURSE shared_libs ${prefix}/lib*/libriskplan_*.so*)
file(GLOB_RECURSE static_libs ${prefix}/lib*/libriskplan_*.a)
if(SHARED)
  # The shared install: both modules as .so (and no static archive), with $ORIGIN in their RUNPATH
  # so libriskplan_ppddl.so finds libriskplan_mdp.so beside it wherever the prefix is moved.
  list(LENGTH shared_libs n)
  if(NOT n EQUAL 2 OR static_libs)
    message(FATAL_ERROR "expected libriskplan_mdp.so and libriskplan_ppddl.so only, got: ${shared_libs} ${static_libs}")
  endif()
  find_program(READELF readelf REQUIRED)
  foreach(lib IN LISTS shared_libs)
    execute_process(COMMAND ${READELF} -d ${lib} OUTPUT_VARIABLE dyn RESULT_VARIABLE rc)
    if(rc OR NOT dyn MATCHES "R(UN)?PATH[^\n]*\\$ORIGIN")
      message(FATAL_ERROR "${lib} has no $ORIGIN RUNPATH:\n${dyn}")
    endif()
  endforeach()
  execute_process(COMMAND ${READELF} -d ${cbuild}/consumer_planning OUTPUT_VARIABLE dyn)
  if(NOT dyn MATCHES "NEEDED[^\n]*libriskplan_ppddl\\.so")
    message(FATAL_ERROR "the consumer does not link libriskplan_ppddl.so dynamically:\n${dyn}")
  endif()
endif()
# Risk-neutral optimum of the shipped tank-field problem (derived in run_consumer.cmake): 53/6.
run(${cbuild}/consumer_planning
    ${SOURCE_DIR}/scenarios/planning/tank_field/domain.pddl
    ${SOURCE_DIR}/scenarios/planning/tank_field/problem.pddl 8.833333333333333)
