# The pybind11 module asiswalk._native: one thin file per core folder.
# pybind11 >= 2.12 is required: older ones read numpy 2's dtype layout wrongly,
# and the module must work with numpy 1.24 (Debian's Blender) and numpy 2 (bpy wheel).
find_package(Python3 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
if(NOT pybind11_DIR)
  execute_process(COMMAND "${Python3_EXECUTABLE}" -m pybind11 --cmakedir
                  OUTPUT_VARIABLE _pybind11_dir OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE _pybind11_rc ERROR_QUIET)
  if(_pybind11_rc EQUAL 0)
    set(pybind11_DIR "${_pybind11_dir}")
  endif()
endif()
find_package(pybind11 2.12 CONFIG REQUIRED)

file(GLOB ASISWALK_BINDING_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
pybind11_add_module(_native ${ASISWALK_BINDING_SOURCES})
target_link_libraries(_native PRIVATE asiswalk_core)
set_target_properties(_native PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY "${ASISWALK_NATIVE_OUTPUT_DIR}")
target_compile_definitions(_native PRIVATE ASISWALK_VERSION="${PROJECT_VERSION}")
