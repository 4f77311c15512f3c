cmake_minimum_required(VERSION 3.21)
# The version lives in pyproject.toml alone: scikit-build-core passes it when it drives this build for the Python
# package, and a plain CMake build reads it from there.
if(DEFINED SKBUILD_PROJECT_VERSION)
  set(NRPLANAR_VERSION ${SKBUILD_PROJECT_VERSION})
else()
  file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/pyproject.toml NRPLANAR_VERSION_LINE REGEX "^version = ")
  string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" NRPLANAR_VERSION "${NRPLANAR_VERSION_LINE}")
endif()
project(nrplanar VERSION ${NRPLANAR_VERSION} LANGUAGES CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(NRPLANAR_TOP ${PROJECT_IS_TOP_LEVEL})
if(SKBUILD)
  set(NRPLANAR_TOP OFF)  # the Python wheel needs only the module
endif()
option(NRPLANAR_BUILD_TESTS "Build the Catch2 tests" ${NRPLANAR_TOP})
option(NRPLANAR_BUILD_EXAMPLES "Build the C++ examples" ${NRPLANAR_TOP})
option(NRPLANAR_BUILD_BENCH "Build the benchmarks (Google Benchmark)" OFF)
option(NRPLANAR_BUILD_PYTHON "Build the Python module" ${SKBUILD})
option(NRPLANAR_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(NRPLANAR_NATIVE "Compile the benchmarks with -march=native" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()
if(NRPLANAR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 CONFIG REQUIRED)

# The header-only model: nrplanar::nrplanar
add_library(nrplanar INTERFACE)
add_library(nrplanar::nrplanar ALIAS nrplanar)
target_include_directories(nrplanar INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(nrplanar INTERFACE cxx_std_17)
target_link_libraries(nrplanar INTERFACE Eigen3::Eigen)

if(NOT SKBUILD)
  install(TARGETS nrplanar EXPORT nrplanarTargets)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT nrplanarTargets NAMESPACE nrplanar:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/nrplanar)
  configure_package_config_file(cmake/nrplanarConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/nrplanarConfig.cmake
                                INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/nrplanar)
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/nrplanarConfigVersion.cmake
                                   COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/nrplanarConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/nrplanarConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/nrplanar)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/sim/CMakeLists.txt)
  add_subdirectory(src/sim)
endif()
if(NRPLANAR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()
if(NRPLANAR_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(NRPLANAR_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(NRPLANAR_BUILD_PYTHON)
  add_subdirectory(bindings)
endif()
