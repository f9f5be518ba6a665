# One place that sets warnings and sanitizers for every target of the project.
function(sss_target_settings target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(SSS_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(SSS_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                             -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# sss_add_library(NAME module SOURCES ... DEPS ...): static library sss_<module>, alias sss::<module>.
function(sss_add_library module)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(sss_${module} STATIC ${ARG_SOURCES})
  add_library(sss::${module} ALIAS sss_${module})
  target_include_directories(sss_${module} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(sss_${module} PUBLIC ${ARG_DEPS})
  sss_target_settings(sss_${module})
endfunction()
