cmake_minimum_required(VERSION 3.21)
project(story2motion VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Long, controllable character animation from a story (Story-to-Motion)")

# ---------------------------------------------------------------------------------------------
# Options. The library itself is header-only; everything else is opt-in or on for a top-level build.
# ---------------------------------------------------------------------------------------------
option(S2M_BUILD_TESTS "Build the doctest suites (tests/)" ${PROJECT_IS_TOP_LEVEL})
option(S2M_BUILD_TOOLS "Build the s2m command-line program (tools/s2m)" ${PROJECT_IS_TOP_LEVEL})
option(S2M_BUILD_BENCH "Build the Google Benchmark executables (bench/)" OFF)
option(S2M_BUILD_FUZZ "Build the libFuzzer targets (tests/fuzz, clang only)" OFF)
option(S2M_BUILD_WASM "Build the embind module (wasm/, Emscripten only)" ${EMSCRIPTEN})
option(S2M_NATIVE_ARCH "Compile everything for this machine's CPU (-march=native: AVX on x86); the
  default is the compiler's portable baseline (SSE2 on x86-64)" OFF)
set(S2M_SANITIZE "" CACHE STRING "Sanitizers for tests and tools, e.g. address,undefined")
set(S2M_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
    "The shared data folder (paper, spec, Bandai and CMU takes); real-data tests skip when absent")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(S2MDependencies)   # find_package of Eigen3, FastFloat (+ nlohmann_json, doctest, ... when needed)
include(S2MWarnings)       # s2m_set_warnings(target)
include(S2MEmscripten)     # -fexceptions -msimd128 for Emscripten builds (no-op otherwise)
if(S2M_NATIVE_ARCH AND NOT EMSCRIPTEN)
  add_compile_options(-march=native)
endif()

# ---------------------------------------------------------------------------------------------
# The header-only library: s2m::s2m
# ---------------------------------------------------------------------------------------------
add_library(s2m INTERFACE)
add_library(s2m::s2m ALIAS s2m)
target_include_directories(s2m INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(s2m INTERFACE cxx_std_20)
target_link_libraries(s2m INTERFACE Eigen3::Eigen FastFloat::fast_float nlohmann_json::nlohmann_json)
# Installed consumers find xxhash.h in the system include folder, where libxxhash-dev puts it.
target_include_directories(s2m SYSTEM INTERFACE $<BUILD_INTERFACE:${S2M_XXHASH_INCLUDE_DIR}>)

if(S2M_BUILD_TOOLS)
  add_subdirectory(tools/s2m)
  add_subdirectory(tools/eval)
endif()
if(S2M_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(S2M_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(S2M_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(S2M_BUILD_WASM AND EMSCRIPTEN)
  add_subdirectory(wasm)
endif()

include(S2MInstall)
