# libFuzzer targets (clang): fuzz_NAME reads arbitrary bytes with one parser and is seeded from
# tests/fixtures/NAME/ by scripts/stages/40-fuzz.sh. Only s2m::error may escape the parser.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "S2M_BUILD_FUZZ needs clang (CXX=clang++)")
endif()
function(s2m_add_fuzzer name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE s2m::s2m)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endfunction()
s2m_add_fuzzer(bvh)
s2m_add_fuzzer(db)
s2m_add_fuzzer(scene)
s2m_add_fuzzer(schedule)
s2m_add_fuzzer(lexicon)
s2m_add_fuzzer(trajectory)
s2m_add_fuzzer(nn)         # the weights file and the network loader, seeded from tests/fixtures/nn
s2m_add_fuzzer(stories)   # the rule-based scheduler, seeded from the story set
target_compile_definitions(fuzz_stories PRIVATE S2M_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
