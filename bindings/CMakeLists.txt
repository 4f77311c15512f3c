find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
# pybind11 from the Python environment that builds the module (pip's pybind11 ships its CMake config inside it).
execute_process(COMMAND ${Python_EXECUTABLE} -m pybind11 --cmakedir OUTPUT_VARIABLE pybind11_cmakedir
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
find_package(pybind11 CONFIG REQUIRED HINTS ${pybind11_cmakedir})
file(GLOB NRPLANAR_BINDING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(_nrplanar MODULE ${NRPLANAR_BINDING_SOURCES})
target_link_libraries(_nrplanar PRIVATE nrplanar::nrplanar)
target_compile_definitions(_nrplanar PRIVATE NRPLANAR_VERSION="${PROJECT_VERSION}")
# Eigen's small kernels are EIGEN_STRONG_INLINE, a plain `inline` for GCC and Clang. In the dual-number code of the
# sensitivities GCC then leaves each copy and sum of a derivative vector as a call, a third of a Dual pass; forced
# inline there, a sensitivity run takes 0.6-0.8 of the time (bench/sensitivity.py). Only blueprints.cpp, which holds all
# of the module's Dual code: on the double code of the other files the same flag cost the plain run 6 %.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/blueprints.cpp PROPERTIES
                              COMPILE_DEFINITIONS "EIGEN_STRONG_INLINE=inline __attribute__((always_inline))")
endif()

# One module for the wheel and for the dev build alike, so that the tests run the linking users get.
option(NRPLANAR_STATIC_SUNDIALS
       "Link the Python module against SUNDIALS's static CVODES, so that it needs no SUNDIALS shared library" ON)
if(TARGET nrplanar_sim AND NRPLANAR_STATIC_SUNDIALS)
  if(NOT TARGET nrplanar_sim_static)
    message(FATAL_ERROR "NRPLANAR_STATIC_SUNDIALS: this SUNDIALS has no static CVODES (SUNDIALS::cvodes_static); "
                        "install it or configure with -DNRPLANAR_STATIC_SUNDIALS=OFF")
  endif()
  target_link_libraries(_nrplanar PRIVATE nrplanar_sim_static)
elseif(TARGET nrplanar_sim)
  target_link_libraries(_nrplanar PRIVATE nrplanar::sim)
endif()
install(TARGETS _nrplanar DESTINATION nrplanar)

# Outside a wheel build, assemble an importable package in the build tree: PYTHONPATH=<build>/python.
if(NOT SKBUILD)
  set_target_properties(_nrplanar PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/nrplanar)
  add_custom_target(nrplanar_python_sources ALL
                    COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/python/nrplanar
                            ${PROJECT_BINARY_DIR}/python/nrplanar)
  add_dependencies(_nrplanar nrplanar_python_sources)
endif()
