# Wraps Debian's OMPL 1.5 (omplConfig.cmake sets OMPL_INCLUDE_DIRS / OMPL_LIBRARIES only) in the
# imported target riskplan_deps::ompl. Used by the build and by the installed riskplanConfig.cmake
# (riskplan::motion links OMPL privately, which a static library still passes on to its consumers).
if(NOT TARGET riskplan_deps::ompl)
  find_package(ompl 1.5 REQUIRED CONFIG)
  add_library(riskplan_deps::ompl INTERFACE IMPORTED)
  set_target_properties(riskplan_deps::ompl PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${OMPL_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${OMPL_LIBRARIES}")
endif()
