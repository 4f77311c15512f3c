# nrplanar::sim: the CVODES closed-loop simulator. Header-only like the rest of nrplanar, so that it compiles with
# the flags of whoever uses it; the target carries the include path and the SUNDIALS libraries.
find_package(SUNDIALS 6.4 CONFIG REQUIRED COMPONENTS cvodes nvecserial sunmatrixdense sunlinsoldense
             sunnonlinsolfixedpoint)

add_library(nrplanar_sim INTERFACE)
add_library(nrplanar::sim ALIAS nrplanar_sim)
set_target_properties(nrplanar_sim PROPERTIES EXPORT_NAME sim)
target_include_directories(nrplanar_sim INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(nrplanar_sim INTERFACE nrplanar::nrplanar SUNDIALS::cvodes SUNDIALS::nvecserial
                                             SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
                                             SUNDIALS::sunnonlinsolfixedpoint)

# The same headers over the static CVODES, for the Python module only (NRPLANAR_STATIC_SUNDIALS in
# bindings/CMakeLists.txt): neither exported nor installed, so C++ users keep the shared libraries.
if(TARGET SUNDIALS::cvodes_static)
  add_library(nrplanar_sim_static INTERFACE)
  target_include_directories(nrplanar_sim_static INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  # libsundials_cvodes.a alone: it bundles the serial N_Vector, the dense matrix and linear solver and the
  # fixed-point solver, while SUNDIALS 6.4's sunlinsoldense_static would drag in libsundials_sunmatrixdense.so.
  # --exclude-libs makes the archive's symbols local to the module, so that a process which also loads the shared
  # SUNDIALS (through another extension) holds two separate copies instead of one interposing on the other.
  target_link_libraries(nrplanar_sim_static INTERFACE nrplanar::nrplanar SUNDIALS::cvodes_static)
  target_link_options(nrplanar_sim_static INTERFACE LINKER:--exclude-libs,ALL)
endif()

if(NOT SKBUILD)
  install(TARGETS nrplanar_sim EXPORT nrplanarTargets)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
