# libFuzzer targets (top-level option RISKPLAN_BUILD_FUZZ). Needs clang: the whole build should use
# the same sanitizers, which tests/fuzz/run_fuzz.sh arranges in its own build directory.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "RISKPLAN_BUILD_FUZZ needs clang (libFuzzer); configure with CXX=clang++")
endif()

add_executable(ppddl_fuzz ppddl_fuzz.cpp)
target_link_libraries(ppddl_fuzz PRIVATE riskplan::ppddl)
target_compile_options(ppddl_fuzz PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
target_link_options(ppddl_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
