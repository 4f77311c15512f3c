find_package(Catch2 2 CONFIG REQUIRED)
include(Catch)

# The harness's plain functions (harness.cpp), compiled once for every test program.
add_library(nrplanar_test_harness STATIC harness.cpp)
target_link_libraries(nrplanar_test_harness PUBLIC nrplanar::nrplanar Catch2::Catch2)
target_compile_options(nrplanar_test_harness PRIVATE -Wall -Wextra $<$<CONFIG:Release>:-O1>)

# One executable per test file (test_<header>.cpp), each linked with the prebuilt Catch2 main and the harness.
file(GLOB NRPLANAR_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src IN LISTS NRPLANAR_TEST_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE nrplanar::nrplanar nrplanar_test_harness Catch2::Catch2WithMain)
  # -O1 in Release: these Eigen-heavy files then compile in about 0.7 of the time (CI builds all of them), and the
  # arithmetic they check is the same (no fast-math, and no FMA contraction without -march). The bench and the
  # consumer test (tests/cpp/consumer, built again with -O3 -march=native) cover the optimised code.
  target_compile_options(${name} PRIVATE -Wall -Wextra $<$<CONFIG:Release>:-O1>)
  if(TARGET nrplanar_sim)
    target_link_libraries(${name} PRIVATE nrplanar::sim)
  endif()
  catch_discover_tests(${name} TEST_PREFIX "${name}.")
endforeach()

# A separate project that finds the installed package, links nrplanar::nrplanar and nrplanar::sim and runs, built
# twice: with the default flags, and with -O3 -march=native, whose run compares its numbers with the first's (the
# ABI tag of include/nrplanar/abi.hpp keeps the two flag sets apart; issue 18).
if(NOT NRPLANAR_SANITIZE)
  set(consumer_prefix ${CMAKE_CURRENT_BINARY_DIR}/consumer-prefix)
  add_test(NAME install.tree COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${consumer_prefix})
  set_tests_properties(install.tree PROPERTIES FIXTURES_SETUP installed)
  set(consumer_default ${CMAKE_CURRENT_BINARY_DIR}/consumer-default.txt)
  foreach(variant IN ITEMS default native)
    set(flags "")
    set(run ${CMAKE_CURRENT_BINARY_DIR}/consumer-${variant}.txt)
    if(variant STREQUAL "native")
      set(flags "-O3 -march=native")
      list(APPEND run --compare ${consumer_default})
    endif()
    add_test(NAME install.consumer.${variant}
             COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer
                     ${CMAKE_CURRENT_BINARY_DIR}/consumer-build-${variant} --build-generator ${CMAKE_GENERATOR}
                     --build-options -DCMAKE_PREFIX_PATH=${consumer_prefix} "-DCMAKE_CXX_FLAGS=${flags}"
                     --test-command consumer ${run})
  endforeach()
  set_tests_properties(install.consumer.default PROPERTIES FIXTURES_REQUIRED installed FIXTURES_SETUP consumer)
  set_tests_properties(install.consumer.native PROPERTIES FIXTURES_REQUIRED "installed;consumer")
endif()
