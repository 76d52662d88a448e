# flythrough_scenes: shot files (JSON) and built-in procedural scenes -> renderer/animation types.
add_library(flythrough_scenes
  error.cpp
  json_reader.cpp
  shot.cpp
  builtin_scenes.cpp
  mesh_builder.cpp
  gltf_loader.cpp
  gltf_preflight.cpp
  gltf_coverage.cpp
  gltf_compression.cpp
  gltf_motion.cpp
  scene_animator.cpp
  framing_variant.cpp
  deform_parse.cpp
  morph_lattice.cpp
  gltf_writer.cpp
  pattern_bake.cpp)
add_library(flythrough::scenes ALIAS flythrough_scenes)
target_include_directories(flythrough_scenes PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flythrough_scenes
  PUBLIC flythrough::animation flythrough::renderer
  PRIVATE nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF TBB::tbb OpenImageIO::OpenImageIO
          draco::draco meshoptimizer::meshoptimizer flythrough_warnings)
