# flythrough_animation: pure maths on GLM types (paths, arc length, timing, rotation, framing),
# with portable/math.h for elementary functions that give the same bits on every CPU.
# No I/O, no Embree, no exceptions in evaluation.
add_library(flythrough_animation
  curve.cpp
  compose.cpp
  toric_path.cpp
  arc_length.cpp
  timing.cpp
  rotation.cpp
  orientation_track.cpp
  frames.cpp
  path_motion.cpp
  camera_rig.cpp
  keyframes.cpp
  framing_metrics.cpp
  deform.cpp
  blend.cpp
  ffd2d.cpp
  image_morph.cpp
  skinning.cpp)
add_library(flythrough::animation ALIAS flythrough_animation)
target_include_directories(flythrough_animation PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(flythrough_animation PUBLIC GLM_FORCE_CTOR_INIT GLM_ENABLE_EXPERIMENTAL)
target_link_libraries(flythrough_animation PUBLIC glm::glm flythrough::portable_math PRIVATE flythrough_warnings)
