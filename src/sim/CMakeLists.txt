# nrplanar::sim: the CVODE driver (compiled; the rest of nrplanar is header-only).
find_package(SUNDIALS 6.4 CONFIG REQUIRED COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense)

add_library(nrplanar_sim STATIC simulator.cpp)
add_library(nrplanar::sim ALIAS nrplanar_sim)
set_target_properties(nrplanar_sim PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME sim)
target_include_directories(nrplanar_sim PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(nrplanar_sim PUBLIC nrplanar::nrplanar
                                   PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
                                           SUNDIALS::sunlinsoldense)
target_compile_options(nrplanar_sim PRIVATE -Wall -Wextra)

if(NOT SKBUILD)
  install(TARGETS nrplanar_sim EXPORT nrplanarTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
