add_executable(demo_5r demo_5r.cpp)
target_link_libraries(demo_5r PRIVATE nrplanar::nrplanar)

# A 1 kHz control loop with a compile-time number of joints (control (16), no allocation in the loop).
add_executable(controller_loop controller_loop.cpp)
target_link_libraries(controller_loop PRIVATE nrplanar::nrplanar)
target_compile_options(controller_loop PRIVATE -Wall -Wextra)

# The closed loop from C++ (issue 18): sim::simulate on the paper's example 1 with a built-in controller and task,
# a user-written controller, an observer that stops the run, the 1 kHz zero-order hold. Each checks its result.
if(TARGET nrplanar_sim)
  foreach(name IN ITEMS sim_line5r user_controller observer_stop sampled_zoh)
    add_executable(${name} ${name}.cpp)
    target_link_libraries(${name} PRIVATE nrplanar::sim)
    target_compile_options(${name} PRIVATE -Wall -Wextra)
    if(NRPLANAR_BUILD_TESTS)
      add_test(NAME example.${name} COMMAND ${name})
    endif()
  endforeach()
endif()
