# Benchmarks (Google Benchmark): table1 (the paper's Table 1), compare (nrplanar vs Pinocchio and MuJoCo, built
# only when they are found) and callgrind_driver (instruction counts). Run them all with bench/run.py.
find_package(benchmark CONFIG REQUIRED)

set(NRPLANAR_PINOCCHIO_PREFIX "" CACHE PATH
    "Prefix with include/pinocchio (e.g. <venv>/lib/python3.X/site-packages/cmeel.prefix of the pip package pin)")
set(NRPLANAR_MUJOCO_DIR "" CACHE PATH
    "Directory with include/mujoco/mujoco.h and libmujoco.so* (e.g. <venv>/lib/python3.X/site-packages/mujoco)")

set(nrplanar_bench_options -O3)
if(NRPLANAR_NATIVE)
  list(APPEND nrplanar_bench_options -march=native)
endif()
list(JOIN nrplanar_bench_options " " nrplanar_bench_flags)
set(nrplanar_bench_flags "g++ ${CMAKE_CXX_COMPILER_VERSION} ${nrplanar_bench_flags}")
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set(nrplanar_bench_flags "clang++ ${CMAKE_CXX_COMPILER_VERSION} ${nrplanar_bench_options}")
endif()

function(nrplanar_add_bench name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE nrplanar::nrplanar benchmark::benchmark)
  target_compile_options(${name} PRIVATE ${nrplanar_bench_options})
  target_compile_definitions(${name} PRIVATE NDEBUG "NRPLANAR_BENCH_FLAGS=\"${nrplanar_bench_flags}\"")
endfunction()

nrplanar_add_bench(table1 table1.cpp)
nrplanar_add_bench(regressor regressor.cpp)
nrplanar_add_bench(contact contact.cpp)
nrplanar_add_bench(callgrind_driver callgrind_driver.cpp)
# -g for readable profiles; valgrind 3.19 cannot execute AVX-512, so the driver stops at AVX2/FMA
target_compile_options(callgrind_driver PRIVATE -g)
if(NRPLANAR_NATIVE)
  target_compile_options(callgrind_driver PRIVATE -mno-avx512f)
endif()

# --- Comparison targets ---------------------------------------------------------------------------------------
set(nrplanar_compare_sources compare.cpp)
set(nrplanar_compare_definitions)
set(nrplanar_compare_libraries)
set(nrplanar_compare_includes)

if(NRPLANAR_PINOCCHIO_PREFIX)
  find_path(NRPLANAR_PINOCCHIO_INCLUDE_DIR pinocchio/algorithm/rnea.hpp
            HINTS ${NRPLANAR_PINOCCHIO_PREFIX}/include NO_DEFAULT_PATH)
  find_path(NRPLANAR_PINOCCHIO_BOOST_INCLUDE_DIR boost/variant.hpp
            HINTS ${NRPLANAR_PINOCCHIO_PREFIX}/include NO_DEFAULT_PATH)
  if(NRPLANAR_PINOCCHIO_INCLUDE_DIR AND NRPLANAR_PINOCCHIO_BOOST_INCLUDE_DIR)
    message(STATUS "bench: Pinocchio headers in ${NRPLANAR_PINOCCHIO_INCLUDE_DIR} (header-only use)")
    # Its own translation unit, with Pinocchio's (and the pip boost's) headers; Eigen is the same system Eigen.
    add_library(nrplanar_bench_pinocchio OBJECT compare_pinocchio.cpp)
    target_include_directories(nrplanar_bench_pinocchio SYSTEM PRIVATE ${NRPLANAR_PINOCCHIO_INCLUDE_DIR})
    target_link_libraries(nrplanar_bench_pinocchio PRIVATE Eigen3::Eigen benchmark::benchmark)
    # -w: GCC 12 reports -Wstringop-overread inside Pinocchio's inlined joint code, not ours
    target_compile_options(nrplanar_bench_pinocchio PRIVATE ${nrplanar_bench_options} -w)
    # the definitions Pinocchio's exported pinocchio_headers target carries
    target_compile_definitions(nrplanar_bench_pinocchio PRIVATE NDEBUG NRPLANAR_BENCH_HAVE_PINOCCHIO
      BOOST_MPL_LIMIT_LIST_SIZE=30 BOOST_MPL_LIMIT_VECTOR_SIZE=30 BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS
      BOOST_FUSION_INVOKE_MAX_ARITY=12)
    list(APPEND nrplanar_compare_sources $<TARGET_OBJECTS:nrplanar_bench_pinocchio>)
    list(APPEND nrplanar_compare_definitions NRPLANAR_BENCH_HAVE_PINOCCHIO)
  else()
    message(WARNING "bench: no Pinocchio headers under NRPLANAR_PINOCCHIO_PREFIX=${NRPLANAR_PINOCCHIO_PREFIX}")
  endif()
endif()

if(NRPLANAR_MUJOCO_DIR)
  find_path(NRPLANAR_MUJOCO_INCLUDE_DIR mujoco/mujoco.h HINTS ${NRPLANAR_MUJOCO_DIR}/include NO_DEFAULT_PATH)
  file(GLOB nrplanar_mujoco_libs ${NRPLANAR_MUJOCO_DIR}/libmujoco.so*)
  if(NRPLANAR_MUJOCO_INCLUDE_DIR AND nrplanar_mujoco_libs)
    list(GET nrplanar_mujoco_libs 0 NRPLANAR_MUJOCO_LIBRARY)
    message(STATUS "bench: MuJoCo ${NRPLANAR_MUJOCO_LIBRARY}")
    add_library(nrplanar_bench_mujoco OBJECT compare_mujoco.cpp)
    target_include_directories(nrplanar_bench_mujoco SYSTEM PRIVATE ${NRPLANAR_MUJOCO_INCLUDE_DIR})
    target_link_libraries(nrplanar_bench_mujoco PRIVATE benchmark::benchmark)
    target_compile_options(nrplanar_bench_mujoco PRIVATE ${nrplanar_bench_options})
    target_compile_definitions(nrplanar_bench_mujoco PRIVATE NDEBUG NRPLANAR_BENCH_HAVE_MUJOCO)
    list(APPEND nrplanar_compare_sources $<TARGET_OBJECTS:nrplanar_bench_mujoco>)
    list(APPEND nrplanar_compare_definitions NRPLANAR_BENCH_HAVE_MUJOCO)
    list(APPEND nrplanar_compare_libraries ${NRPLANAR_MUJOCO_LIBRARY})
  else()
    message(WARNING "bench: no libmujoco.so and include/mujoco under NRPLANAR_MUJOCO_DIR=${NRPLANAR_MUJOCO_DIR}")
  endif()
endif()

if(nrplanar_compare_definitions)
  nrplanar_add_bench(compare ${nrplanar_compare_sources})
  target_compile_definitions(compare PRIVATE ${nrplanar_compare_definitions})
  target_link_libraries(compare PRIVATE ${nrplanar_compare_libraries})
  if(NRPLANAR_MUJOCO_LIBRARY)
    get_filename_component(nrplanar_mujoco_libdir ${NRPLANAR_MUJOCO_LIBRARY} DIRECTORY)
    set_target_properties(compare PROPERTIES BUILD_RPATH ${nrplanar_mujoco_libdir})
  endif()
endif()

# Clearance queries per second (issue 12); bench/clearance_numpy.py times a numpy version beside it.
nrplanar_add_bench(clearance clearance.cpp)

# The closed loop from C++ (issue 18): the paper's example 1 for 10 s through sim::simulate, and its pieces;
# bench/sim_compare.py runs it beside the Python and scipy routes.
if(TARGET nrplanar_sim)
  nrplanar_add_bench(sim_loop sim_loop.cpp)
  target_link_libraries(sim_loop PRIVATE nrplanar::sim)
  target_include_directories(sim_loop PRIVATE ${PROJECT_SOURCE_DIR}/examples)  # example1.hpp: the same setup
  target_compile_options(sim_loop PRIVATE -g)
  nrplanar_add_bench(sim_obstacles sim_obstacles.cpp)  # issue 12: the world's cost beside the plain run
  target_link_libraries(sim_obstacles PRIVATE nrplanar::sim)
  nrplanar_add_bench(sim_snake sim_snake.cpp)  # issue 17: 10 ... 1000 links on a circle, the growth with n
  target_link_libraries(sim_snake PRIVATE nrplanar::sim)
endif()
