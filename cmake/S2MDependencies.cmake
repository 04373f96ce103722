# Every dependency comes from Debian's packages (or, for the browser, npm). Nothing is vendored.
include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)   # core math
find_package(FastFloat REQUIRED)              # number parsing in the text readers (libfast-float-dev)
find_package(nlohmann_json 3.11 REQUIRED)     # JSON files and the database's metadata
# xxHash (libxxhash-dev) is used header-only (XXH_INLINE_ALL) for the database checksum; it ships
# no CMake config, and its header sits directly in the system include folder.
find_path(S2M_XXHASH_INCLUDE_DIR xxhash.h REQUIRED)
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
