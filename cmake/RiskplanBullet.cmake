# Wraps Debian's double-precision Bullet (libbullet-dev: pkg-config module bullet-float64, which
# defines BT_USE_DOUBLE_PRECISION) in the imported target riskplan_deps::bullet. Used by the build
# and by the installed riskplanConfig.cmake (riskplan::sim links Bullet privately, which a static
# library still passes on to its consumers).
if(NOT TARGET riskplan_deps::bullet)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(RISKPLAN_BULLET REQUIRED IMPORTED_TARGET bullet-float64)
  add_library(riskplan_deps::bullet INTERFACE IMPORTED)
  set_target_properties(riskplan_deps::bullet PROPERTIES INTERFACE_LINK_LIBRARIES PkgConfig::RISKPLAN_BULLET)
endif()
