add_executable(demo_5r demo_5r.cpp)
target_link_libraries(demo_5r PRIVATE nrplanar::nrplanar)
