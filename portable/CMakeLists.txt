# flythrough_portable_math: elementary functions that give the same bits on every x86-64 CPU
# (SLEEF's deterministic, FMA-free scalar functions), used by everything that affects pixels.
add_library(flythrough_portable_math INTERFACE)
add_library(flythrough::portable_math ALIAS flythrough_portable_math)
target_include_directories(flythrough_portable_math INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(flythrough_portable_math INTERFACE PkgConfig::SLEEF glm::glm)
