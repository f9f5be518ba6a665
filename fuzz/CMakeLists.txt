# libFuzzer targets (clang only): configure a separate build with -DSSS_FUZZ=ON and
# CMAKE_CXX_COMPILER=clang++; tests/fuzz/run_fuzz.sh does it and runs each target briefly.
foreach(target xtf_fuzz jsf_fuzz)
  add_executable(${target} ${target}.cc)
  target_link_libraries(${target} PRIVATE sss::xtf sss::jsf)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  sss_target_settings(${target})
endforeach()
