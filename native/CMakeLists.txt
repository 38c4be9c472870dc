# Core: pure C++17, no Python. Every .cpp under native/asiswalk/ belongs to it,
# so adding an algorithm is adding its header and source, nothing else.
file(GLOB_RECURSE ASISWALK_CORE_SOURCES CONFIGURE_DEPENDS
     "${CMAKE_CURRENT_SOURCE_DIR}/asiswalk/*.cpp")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(nanoflann REQUIRED)
# Debian ships OpenVDB's find-module, not a config file.
list(APPEND CMAKE_MODULE_PATH "/usr/lib/x86_64-linux-gnu/cmake/OpenVDB"
                              "/usr/lib/cmake/OpenVDB" "/usr/local/lib/cmake/OpenVDB")
find_package(OpenVDB REQUIRED COMPONENTS openvdb)
find_package(TBB REQUIRED)

add_library(asiswalk_core STATIC ${ASISWALK_CORE_SOURCES})
target_include_directories(asiswalk_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(asiswalk_core PUBLIC Eigen3::Eigen nanoflann::nanoflann
                      OpenVDB::openvdb TBB::tbb Threads::Threads)
target_compile_options(asiswalk_core PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wno-unused-parameter>)

if(ASISWALK_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(ASISWALK_BUILD_PYTHON)
  add_subdirectory(bindings)
endif()
if(ASISWALK_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
