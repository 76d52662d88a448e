# flythrough_bench: render throughput against raw Embree ray casting, measured in one run.
add_executable(flythrough_bench render_bench.cpp)
target_link_libraries(flythrough_bench PRIVATE flythrough_app_core flythrough::renderer flythrough::scenes flythrough::animation
  TBB::tbb flythrough_warnings)
target_compile_definitions(flythrough_bench PRIVATE FLYTHROUGH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

find_package(benchmark CONFIG REQUIRED)
add_executable(flythrough_animation_bench animation_bench.cpp)
target_link_libraries(flythrough_animation_bench PRIVATE flythrough::animation benchmark::benchmark flythrough_warnings)

add_executable(flythrough_deform_bench deform_bench.cpp)
target_link_libraries(flythrough_deform_bench PRIVATE flythrough::animation benchmark::benchmark TBB::tbb flythrough_warnings)

# flythrough_update_bench: deform + BVH update per frame for a 1M-triangle mesh (refit vs rebuild).
add_executable(flythrough_update_bench update_bench.cpp)
target_link_libraries(flythrough_update_bench PRIVATE flythrough::renderer flythrough::animation TBB::tbb flythrough_warnings)

# flythrough_output_bench: the cost of writing and recording frames (overlapped vs after each frame).
add_executable(flythrough_output_bench output_bench.cpp)
target_link_libraries(flythrough_output_bench PRIVATE flythrough_app_core TBB::tbb flythrough_warnings)

# flythrough_startup_bench: from the command to the first traced ray, per model (own process each).
add_executable(flythrough_startup_bench startup_bench.cpp)
target_link_libraries(flythrough_startup_bench PRIVATE flythrough::renderer flythrough::scenes flythrough::animation flythrough_warnings)
target_compile_definitions(flythrough_startup_bench PRIVATE FLYTHROUGH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
