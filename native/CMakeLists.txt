# Core: pure C++17, no Python. One static library per folder of native/asiswalk/
# (asiswalk_<folder>), linked to the folders it builds on, so a test of one folder
# builds only what it needs. Adding an algorithm is adding its .hpp and .cpp.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(nanoflann REQUIRED)
# Debian ships OpenVDB's find-module, not a config file.
list(APPEND CMAKE_MODULE_PATH "/usr/lib/x86_64-linux-gnu/cmake/OpenVDB"
                              "/usr/lib/cmake/OpenVDB" "/usr/local/lib/cmake/OpenVDB")
find_package(OpenVDB REQUIRED COMPONENTS openvdb)
find_package(TBB REQUIRED)

set(ASISWALK_CORE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/asiswalk")

# asiswalk_<name> from the .cpp files of <dir> (not recursive), linked to <deps>.
function(asiswalk_folder_library name dir)
  file(GLOB sources CONFIGURE_DEPENDS "${dir}/*.cpp")
  if(sources)
    add_library(asiswalk_${name} STATIC ${sources})
    target_link_libraries(asiswalk_${name} PUBLIC ${ARGN})
    target_compile_options(asiswalk_${name} PRIVATE
      $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wno-unused-parameter>)
  else()
    add_library(asiswalk_${name} INTERFACE)
    target_link_libraries(asiswalk_${name} INTERFACE ${ARGN})
  endif()
endfunction()

# asiswalk_base: error and progress types (native/asiswalk/*.cpp) and the third-party deps.
asiswalk_folder_library(base "${ASISWALK_CORE_DIR}")
get_target_property(_base_type asiswalk_base TYPE)
if(_base_type STREQUAL "INTERFACE_LIBRARY")
  set(_scope INTERFACE)
else()
  set(_scope PUBLIC)
endif()
target_include_directories(asiswalk_base ${_scope} "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(asiswalk_base ${_scope} Eigen3::Eigen nanoflann::nanoflann
                      OpenVDB::openvdb TBB::tbb Threads::Threads)

# The folders and what each builds on.
asiswalk_folder_library(cloud "${ASISWALK_CORE_DIR}/cloud" asiswalk_base)
asiswalk_folder_library(io    "${ASISWALK_CORE_DIR}/io"    asiswalk_cloud asiswalk_base)
asiswalk_folder_library(env   "${ASISWALK_CORE_DIR}/env"   asiswalk_cloud asiswalk_base)
asiswalk_folder_library(sim   "${ASISWALK_CORE_DIR}/sim"   asiswalk_cloud asiswalk_base)
asiswalk_folder_library(route "${ASISWALK_CORE_DIR}/route" asiswalk_env asiswalk_base)
asiswalk_folder_library(body  "${ASISWALK_CORE_DIR}/body"  asiswalk_base)
asiswalk_folder_library(gait  "${ASISWALK_CORE_DIR}/gait"  asiswalk_body asiswalk_route
                        asiswalk_env asiswalk_base)

# Everything, for the bindings and benchmarks.
add_library(asiswalk_core INTERFACE)
target_link_libraries(asiswalk_core INTERFACE asiswalk_sim asiswalk_io asiswalk_gait asiswalk_route
                      asiswalk_env asiswalk_body asiswalk_cloud asiswalk_base)

if(ASISWALK_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(ASISWALK_BUILD_PYTHON)
  add_subdirectory(bindings)
endif()
if(ASISWALK_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
