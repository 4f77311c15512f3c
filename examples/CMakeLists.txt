add_executable(demo_5r demo_5r.cpp)
target_link_libraries(demo_5r PRIVATE nrplanar::nrplanar)

# A 1 kHz control loop with a compile-time number of joints (control (16), no allocation in the loop).
add_executable(controller_loop controller_loop.cpp)
target_link_libraries(controller_loop PRIVATE nrplanar::nrplanar)
target_compile_options(controller_loop PRIVATE -Wall -Wextra)
