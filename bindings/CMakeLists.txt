find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
file(GLOB NRPLANAR_BINDING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(_nrplanar MODULE ${NRPLANAR_BINDING_SOURCES})
target_link_libraries(_nrplanar PRIVATE nrplanar::nrplanar)
if(TARGET nrplanar_sim)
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
