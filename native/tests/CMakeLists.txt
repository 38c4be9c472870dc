# One test executable per core folder (tests/<folder>/*.cpp -> test_<folder>, linked
# to asiswalk_<folder>; tests/core/ tests the base types), doctest, run by ctest.
find_path(DOCTEST_INCLUDE_DIR doctest/doctest.h REQUIRED)
add_library(asiswalk_test_main STATIC test_main.cpp)
target_include_directories(asiswalk_test_main PUBLIC "${DOCTEST_INCLUDE_DIR}"
                           "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(asiswalk_test_main PUBLIC asiswalk_base)
# Tests find files they need (../shared/data, assets/) relative to the source tree.
target_compile_definitions(asiswalk_test_main PUBLIC
  ASISWALK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

file(GLOB ASISWALK_TEST_FOLDERS LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(folder ${ASISWALK_TEST_FOLDERS})
  if(IS_DIRECTORY "${folder}")
    get_filename_component(name "${folder}" NAME)
    file(GLOB sources CONFIGURE_DEPENDS "${folder}/*.cpp")
    if(sources)
      add_executable(test_${name} ${sources})
      if(TARGET asiswalk_${name})
        target_link_libraries(test_${name} PRIVATE asiswalk_${name})
      endif()
      target_link_libraries(test_${name} PRIVATE asiswalk_test_main)
      add_test(NAME ${name} COMMAND test_${name})
    endif()
  endif()
endforeach()
