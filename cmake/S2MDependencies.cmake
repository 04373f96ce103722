# Every dependency comes from Debian's packages (or, for the browser, npm). Nothing is vendored.
include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)   # core math
find_package(FastFloat REQUIRED)              # number parsing in the text readers (libfast-float-dev)

# Only what is built needs the rest.
if(S2M_BUILD_TOOLS OR S2M_BUILD_TESTS OR S2M_BUILD_WASM)
  find_package(nlohmann_json 3.11 REQUIRED)
endif()
if(S2M_BUILD_TOOLS AND NOT EMSCRIPTEN)
  find_package(CLI11 2.1 REQUIRED)
endif()
if(S2M_BUILD_TESTS)
  find_package(doctest REQUIRED)
  include(doctest)
endif()
if(S2M_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
