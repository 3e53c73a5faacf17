find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 3.1 CONFIG REQUIRED)  # pyproject.toml pins the version the stubs come from
pybind11_add_module(_core MODULE module.cpp bind_mdp.cpp bind_ppddl.cpp bind_mapping.cpp bind_motion.cpp bind_sim.cpp)
target_link_libraries(_core PRIVATE riskplan::ppddl riskplan::mdp riskplan::mapping riskplan::motion riskplan::sim)
install(TARGETS _core LIBRARY DESTINATION riskplan COMPONENT python)

# The git describe of the source tree at configure time (scikit-build-core configures on every build), for
# `riskplan --version`; empty outside a git checkout (an sdist), where the version alone is printed.
find_package(Git QUIET)
set(RISKPLAN_GIT_DESCRIBE "")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --tags --always --dirty WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE RISKPLAN_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/_build_info.py
     CONTENT "# Written by cpp/bindings/CMakeLists.txt when the extension was built.\nGIT_DESCRIBE = \"@RISKPLAN_GIT_DESCRIBE@\"\n"
     @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/_build_info.py DESTINATION riskplan COMPONENT python)
