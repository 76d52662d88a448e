include(GoogleTest)

# One test binary per module; each test is discovered into CTest on its own.
function(flythrough_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main flythrough_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS ${name})
endfunction()

flythrough_test(animation_tests
  SOURCES animation/curve_test.cpp animation/arc_length_test.cpp animation/timing_test.cpp
          animation/rotation_test.cpp animation/camera_rig_test.cpp animation/orientation_track_test.cpp
          animation/frames_test.cpp animation/keyframes_test.cpp animation/framing_metrics_test.cpp
          animation/deform_test.cpp animation/blend_test.cpp animation/ffd2d_test.cpp animation/image_morph_test.cpp animation/skinning_test.cpp animation/compose_test.cpp animation/toric_path_test.cpp
  LIBS flythrough::animation)

flythrough_test(renderer_tests
  SOURCES renderer/camera_test.cpp renderer/sampler_test.cpp renderer/portable_math_test.cpp renderer/integrator_test.cpp
          renderer/exr_writer_test.cpp renderer/texture_test.cpp renderer/shading_test.cpp renderer/sky_test.cpp
          renderer/mesh_ops_test.cpp renderer/frame_checksum_test.cpp renderer/ray_scene_test.cpp renderer/path_tracer_test.cpp
          renderer/atomic_file_test.cpp renderer/sha256_test.cpp renderer/pattern_test.cpp
          renderer/surface_features_test.cpp renderer/material_layers_test.cpp renderer/ray_origin_test.cpp renderer/emitters_test.cpp
          renderer/normal_map_sphere_test.cpp renderer/lens_test.cpp renderer/motion_blur_test.cpp renderer/clearance_test.cpp
  LIBS flythrough::renderer flythrough::scenes flythrough::animation OpenImageIO::OpenImageIO OpenEXR::OpenEXR TBB::tbb)
target_compile_definitions(renderer_tests PRIVATE FLYTHROUGH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

flythrough_test(report_tests
  SOURCES report/contact_sheet_test.cpp report/plot_test.cpp report/plan_view_test.cpp
  LIBS flythrough::report flythrough::renderer OpenImageIO::OpenImageIO)

flythrough_test(scenes_tests
  SOURCES scenes/shot_test.cpp scenes/json_reader_test.cpp scenes/error_test.cpp scenes/builtin_scenes_test.cpp scenes/gltf_loader_test.cpp
          scenes/framing_variant_test.cpp scenes/gltf_animation_test.cpp scenes/deform_parse_test.cpp
          scenes/gltf_writer_test.cpp scenes/morph_lattice_test.cpp scenes/scene_deform_test.cpp scenes/gltf_primitives_test.cpp
          scenes/gltf_hostile_test.cpp scenes/gltf_skin_test.cpp scenes/gltf_coverage_test.cpp scenes/gltf_compression_test.cpp
          scenes/pattern_bake_test.cpp
  LIBS flythrough::scenes flythrough::renderer TinyGLTF::TinyGLTF meshoptimizer::meshoptimizer)
target_compile_definitions(scenes_tests PRIVATE FLYTHROUGH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

flythrough_test(app_tests
  SOURCES app/cli_test.cpp app/sequence_cli_test.cpp app/compare_test.cpp app/morph_test.cpp app/export_look_test.cpp app/camera_effects_test.cpp
          app/portable_test.cpp app/verify_ci_test.cpp app/cli_errors_test.cpp app/bad_inputs_test.cpp app/plan_cli_test.cpp
  LIBS flythrough_app_core flythrough::renderer flythrough::scenes OpenImageIO::OpenImageIO)
if(FLYTHROUGH_SANITIZE)
  target_compile_definitions(app_tests PRIVATE FLYTHROUGH_SANITIZED=1)  # no ulimit -v in the catalogue
endif()
add_executable(libm_probe app/libm_probe.cpp)  # glibc's own maths, for the portable test
add_dependencies(app_tests flythrough libm_probe)
target_compile_definitions(app_tests PRIVATE FLYTHROUGH_EXE="$<TARGET_FILE:flythrough>" LIBM_PROBE_EXE="$<TARGET_FILE:libm_probe>"
                                             FLYTHROUGH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

flythrough_test(app_core_tests
  SOURCES app/manifest_test.cpp app/shot_hash_test.cpp app/sequence_test.cpp app/shot_input_test.cpp app/ordered_worker_test.cpp app/device_config_test.cpp
          app/frame_summary_test.cpp app/path_check_test.cpp
  LIBS flythrough_app_core)
target_compile_definitions(app_core_tests PRIVATE FLYTHROUGH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# End to end against real Slurm daemons: a one-node cluster bound to 127.0.0.1 (skipped, with
# the reason, where the daemons cannot start).
add_test(NAME Slurm.RealClusterRendersCancelsResumesAndVerifies
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_cluster_test.sh $<TARGET_FILE:flythrough> ${PROJECT_SOURCE_DIR})
set_tests_properties(Slurm.RealClusterRendersCancelsResumesAndVerifies PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 RUN_SERIAL TRUE)
