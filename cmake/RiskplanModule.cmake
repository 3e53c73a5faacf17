# riskplan_add_module(<name> DEPENDS <targets...>)
# Builds cpp/<name>/src/*.cpp into the library riskplan_<name> (static, or shared with
# BUILD_SHARED_LIBS=ON) with the alias riskplan::<name>, public headers in cpp/<name>/include, and
# installs both, exported in riskplan_<name>Targets.cmake (one file per module, so that the package
# config loads only the requested components).
function(riskplan_add_module name)
  cmake_parse_arguments(ARG "" "" "DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  add_library(riskplan_${name} ${_sources})
  add_library(riskplan::${name} ALIAS riskplan_${name})
  set_target_properties(riskplan_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME riskplan_${name})
  target_include_directories(riskplan_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(riskplan_${name} PUBLIC cxx_std_17)
  target_compile_options(riskplan_${name} PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wno-unused-parameter>)
  if(ARG_DEPENDS)
    target_link_libraries(riskplan_${name} PUBLIC ${ARG_DEPENDS})
  endif()
  if(ARG_PRIVATE_DEPENDS)
    target_link_libraries(riskplan_${name} PRIVATE ${ARG_PRIVATE_DEPENDS})
  endif()
  install(TARGETS riskplan_${name} EXPORT riskplan_${name}Targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
  install(EXPORT riskplan_${name}Targets NAMESPACE riskplan:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/riskplan COMPONENT dev)
endfunction()
