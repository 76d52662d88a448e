cmake_minimum_required(VERSION 3.25)
project(flythrough VERSION 0.1.0 LANGUAGES CXX)

# Release by default: renders are slow in Debug and users expect optimised binaries.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FLYTHROUGH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FLYTHROUGH_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(FLYTHROUGH_WERROR "Treat compiler warnings as errors" OFF)
option(FLYTHROUGH_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(cmake/warnings.cmake)

find_package(glm CONFIG REQUIRED)
find_package(embree 3 CONFIG REQUIRED)
find_package(OpenEXR CONFIG REQUIRED)
find_package(Imath CONFIG REQUIRED)
find_package(OpenImageIO CONFIG REQUIRED)
# Debian 12's OpenImageIO config names /usr/include/opencv4 (absent unless OpenCV's headers are
# installed) as an include directory, which CMake rejects: keep only directories that exist.
foreach(prop INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
  get_target_property(dirs OpenImageIO::OpenImageIO ${prop})
  if(dirs)
    set(kept)
    foreach(d IN LISTS dirs)
      if(EXISTS "${d}")
        list(APPEND kept "${d}")
      endif()
    endforeach()
    set_target_properties(OpenImageIO::OpenImageIO PROPERTIES ${prop} "${kept}")
  endif()
endforeach()
find_package(TBB CONFIG REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 for frame checksums
find_package(draco CONFIG REQUIRED)          # KHR_draco_mesh_compression (libdraco-dev)
find_package(meshoptimizer CONFIG REQUIRED)  # EXT_meshopt_compression (libmeshoptimizer-dev)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SLEEF REQUIRED IMPORTED_TARGET sleef)  # deterministic elementary functions (libsleef-dev)

add_subdirectory(portable)
add_subdirectory(animation)
add_subdirectory(renderer)
add_subdirectory(scenes)
add_subdirectory(app)

if(FLYTHROUGH_BUILD_TESTS)
  enable_testing()
  find_package(GTest CONFIG REQUIRED)
  add_subdirectory(tests)
endif()

if(FLYTHROUGH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
