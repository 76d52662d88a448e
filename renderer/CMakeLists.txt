# flythrough_renderer: Embree scene, camera, integrators, film, EXR output and checksums.
# Knows nothing about shot files.
add_library(flythrough_renderer
  ray_scene.cpp
  camera.cpp
  sky.cpp
  integrator.cpp
  direct_integrator.cpp
  exr_writer.cpp
  texture.cpp
  mesh_ops.cpp
  shading.cpp
  path_tracer.cpp
  emitters.cpp
  atomic_file.cpp
  sha256.cpp
  frame_checksum.cpp)
add_library(flythrough::renderer ALIAS flythrough_renderer)
target_include_directories(flythrough_renderer PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(flythrough_renderer PUBLIC GLM_FORCE_CTOR_INIT GLM_ENABLE_EXPERIMENTAL)
target_link_libraries(flythrough_renderer
  PUBLIC glm::glm flythrough::portable_math
  PRIVATE embree OpenEXR::OpenEXR OpenSSL::Crypto Imath::Imath OpenImageIO::OpenImageIO TBB::tbb flythrough_warnings)
