# Benchmarks (Google Benchmark). Never run in CI; scripts/bench.sh builds and runs them.
function(s2m_add_benchmark name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE s2m::s2m benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE S2M_UNPACK_DIR="${CMAKE_BINARY_DIR}/data"
                                             S2M_SHARED_DIR="${S2M_SHARED_DIR}"
                                             S2M_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  s2m_set_warnings(${name})
endfunction()

s2m_add_benchmark(bench_bvh)
s2m_add_benchmark(bench_db)
s2m_add_benchmark(bench_path)
s2m_add_benchmark(bench_match)
find_package(nanoflann CONFIG REQUIRED)
target_link_libraries(bench_match PRIVATE nanoflann::nanoflann)
s2m_add_benchmark(bench_retrieve)
s2m_add_benchmark(bench_nn)
# Eigen 3.4's AVX-512 transposes trip GCC 12's -Wmaybe-uninitialized (_mm512_undefined_ps).
target_compile_options(bench_nn PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
s2m_add_benchmark(bench_blend)
target_compile_options(bench_blend PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
