# libFuzzer targets of the parsers of outside input (scripts/fuzz.sh builds and runs them).
# Included from the top-level CMakeLists.txt when MBTRACK_FUZZ is ON (clang only): every
# library is then built with -fsanitize=fuzzer-no-link,address,undefined.
file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzzer.cc)
add_custom_target(mbtrack_fuzzers)
foreach(source ${fuzz_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE ${MBTRACK_WARNINGS} ${MBTRACK_OPT_FLAGS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE mbtrack_io)
  add_dependencies(mbtrack_fuzzers ${name})
endforeach()
