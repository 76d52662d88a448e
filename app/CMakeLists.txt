# The flythrough command line. Thin: parses options, runs scenes/animation/renderer, prints
# errors as "file: where: message" and maps them to exit codes.
add_executable(flythrough main.cpp render_command.cpp poses_command.cpp pose_table.cpp
  compare_command.cpp morph_command.cpp progress.cpp)
target_link_libraries(flythrough PRIVATE flythrough::scenes flythrough::renderer flythrough::animation
  CLI11::CLI11 TBB::tbb nlohmann_json::nlohmann_json OpenImageIO::OpenImageIO flythrough_warnings)
target_compile_definitions(flythrough PRIVATE FLYTHROUGH_VERSION="${PROJECT_VERSION}")
