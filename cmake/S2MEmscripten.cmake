# Flags for every target of an Emscripten build (a no-op otherwise). Include it from the top level
# before any target is defined, so the library's headers, the test suites and wasm/ all get them.
#
#   -fexceptions  the library reports bad input by throwing s2m::error; Emscripten compiles with
#                 exception catching disabled unless this is given at compile AND link time (it
#                 then links libc++-except / libc++abi-except from the prebuilt sysroot).
#   -msimd128     WebAssembly SIMD (node 20 and Chromium run it); Eigen auto-vectorises with it and
#                 hand-written <wasm_simd128.h> kernels need it.
# Release builds use CMake's -O3 for both compiling and linking (emcc optimises at link time too).
if(NOT EMSCRIPTEN)
  return()
endif()

add_compile_options(-fexceptions -msimd128)
add_link_options(-fexceptions -msimd128)

if(NOT DEFINED ENV{NODE_PATH})
  message(WARNING "NODE_PATH is not set: Debian's emcc needs NODE_PATH=/usr/share/nodejs at link "
                  "time or fails with \"Cannot find module 'acorn'\" (scripts/stages/50-wasm.sh sets it)")
endif()
