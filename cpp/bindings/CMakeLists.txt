find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 3.1 CONFIG REQUIRED)  # pyproject.toml pins the version the stubs come from
pybind11_add_module(_core MODULE module.cpp bind_mdp.cpp bind_ppddl.cpp bind_mapping.cpp bind_motion.cpp bind_sim.cpp)
target_link_libraries(_core PRIVATE riskplan::ppddl riskplan::mdp riskplan::mapping riskplan::motion riskplan::sim)
install(TARGETS _core LIBRARY DESTINATION riskplan COMPONENT python)
