# libFuzzer targets: every native/fuzz/fuzz_<name>.cpp becomes the executable
# fuzz_<name>, built with clang -fsanitize=fuzzer,address. A target links
# asiswalk_core unless its source names its libraries in a comment line
#   // fuzz-links: asiswalk_io
# (so a reader's fuzzer builds only what it needs). scripts/fuzz.sh configures
# a clang build with -DASISWALK_BUILD_FUZZ=ON and runs each target for a
# bounded time; `asiswalk_fuzz_all` builds them all.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "ASISWALK_BUILD_FUZZ needs clang (libFuzzer); got ${CMAKE_CXX_COMPILER_ID}: "
                  "no fuzz targets")
  return()
endif()

add_custom_target(asiswalk_fuzz_all)
file(GLOB fuzz_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp")
foreach(src ${fuzz_sources})
  get_filename_component(name "${src}" NAME_WE)
  file(STRINGS "${src}" link_line REGEX "^// fuzz-links:")
  set(libs asiswalk_core)
  if(link_line)
    string(REGEX REPLACE "^// fuzz-links:[ ]*" "" libs "${link_line}")
    separate_arguments(libs)
  endif()
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE ${libs})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address -g)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address)
  add_dependencies(asiswalk_fuzz_all ${name})
endforeach()
