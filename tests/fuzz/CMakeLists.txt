# libFuzzer targets (top-level option RISKPLAN_BUILD_FUZZ), one per C++ reader, and the seed
# writer of the formats without shipped files. Needs clang; the `asan` preset (CMakePresets.json)
# builds the whole tree with ASan, UBSan and the fuzzer's coverage (-fsanitize=fuzzer-no-link), so
# errors inside the libraries are reported too; tests/fuzz/run_fuzz.sh runs them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "RISKPLAN_BUILD_FUZZ needs clang (libFuzzer); configure with CXX=clang++ or use the asan preset")
endif()

set(_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
# target=module of the reader it fuzzes
foreach(spec ppddl_fuzz=ppddl mesh_fuzz=mapping map_fuzz=mapping roadmap_json_fuzz=mapping trajectory_json_fuzz=motion)
  string(REPLACE "=" ";" spec "${spec}")
  list(GET spec 0 target)
  list(GET spec 1 module)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE riskplan::${module})
  target_compile_options(${target} PRIVATE ${_fuzz_flags})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()

add_executable(fuzz_seeds fuzz_seeds.cpp)
target_link_libraries(fuzz_seeds PRIVATE riskplan::mapping riskplan::motion)
