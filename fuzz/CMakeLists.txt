# libFuzzer targets (clang only; FLYTHROUGH_FUZZ=ON, which also turns on the sanitisers): one per
# parser of outside input. Each calls the parser on the fuzzer's bytes; a located input error is
# the expected answer to nonsense, anything else (a crash, a sanitiser report, another exception,
# a hang or runaway memory) is a finding. Run them with scripts/fuzz.sh.
function(flythrough_fuzzer name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN} flythrough_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

flythrough_fuzzer(fuzz_shot shot_fuzzer.cpp flythrough::scenes)
flythrough_fuzzer(fuzz_gltf gltf_fuzzer.cpp flythrough::scenes)
flythrough_fuzzer(fuzz_lattice lattice_fuzzer.cpp flythrough::scenes)
flythrough_fuzzer(fuzz_manifest manifest_fuzzer.cpp flythrough_app_core)
add_custom_target(fuzzers DEPENDS fuzz_shot fuzz_gltf fuzz_lattice fuzz_manifest)
