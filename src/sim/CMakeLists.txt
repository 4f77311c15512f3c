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

if(NOT SKBUILD)
  install(TARGETS nrplanar_sim EXPORT nrplanarTargets)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
