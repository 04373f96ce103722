# The embind module s2m_wasm: an ES6 module factory (s2m_wasm.mjs + s2m_wasm.wasm in this build
# folder) for the web demo (web_demo/ copies both into web_demo/src/generated/) and node.
#
# To add bindings, add a .cpp with its own EMSCRIPTEN_BINDINGS(unique_name) block to
# S2M_WASM_SOURCES; helpers shared by the bindings are in js_util.hpp. Sources are compiled into
# the executable itself (not a static library) so that no binding block is dropped by the linker.
set(S2M_WASM_SOURCES
  bindings.cpp            # version(), bvhInfo(text)
  schedule_bindings.cpp   # loadLexicon, defaultVocabulary, ruleSchedule, LlmConversation (llm_fetch.mjs drives it)
  pipeline_bindings.cpp   # loadDatabase, loadTransitionNetwork, generate, beginGeneration, generateSchedule, skeleton, frames, hipPositions, bvh, glb
)

add_executable(s2m_wasm ${S2M_WASM_SOURCES})
set_target_properties(s2m_wasm PROPERTIES SUFFIX ".mjs")
target_link_libraries(s2m_wasm PRIVATE s2m::s2m)
target_include_directories(s2m_wasm PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
s2m_set_warnings(s2m_wasm)
# The bindings catch s2m::error: exceptions on here even if cmake/S2MEmscripten.cmake is not included.
target_compile_options(s2m_wasm PRIVATE -fexceptions -msimd128)
target_link_options(s2m_wasm PRIVATE
  -lembind
  -sMODULARIZE=1
  -sEXPORT_ES6=1
  -sEXPORT_NAME=createS2M
  -sALLOW_MEMORY_GROWTH=1
  -sENVIRONMENT=web,worker      # node works too, given {wasmBinary} (its ES6 node path needs __dirname)
  -fexceptions)

# The module under node, without a browser: the same checks as tests/browser/smoke.mjs.
if(S2M_BUILD_TESTS)
  add_test(NAME wasm_module_node
           COMMAND ${CMAKE_CROSSCOMPILING_EMULATOR} ${CMAKE_CURRENT_SOURCE_DIR}/test_module.mjs
                   $<TARGET_FILE:s2m_wasm> ${PROJECT_SOURCE_DIR}/tests/fixtures)
  set_tests_properties(wasm_module_node PROPERTIES TIMEOUT 60)
  add_test(NAME wasm_pipeline_node
           COMMAND ${CMAKE_CROSSCOMPILING_EMULATOR} ${CMAKE_CURRENT_SOURCE_DIR}/test_pipeline_module.mjs
                   $<TARGET_FILE:s2m_wasm> ${PROJECT_SOURCE_DIR})
  set_tests_properties(wasm_pipeline_node PROPERTIES TIMEOUT 300)

  # llm_fetch.mjs (fetch() as the LLM scheduler's transport) against tests/cli/fake_llm.py on
  # 127.0.0.1. It needs node's fetch(), which the emulator's --no-experimental-fetch turns off: plain node.
  set(S2M_NODE_WITH_FETCH /usr/bin/node CACHE FILEPATH "node 18+ (with fetch()) for wasm_llm_fetch_node")
  add_test(NAME wasm_llm_fetch_node
           COMMAND ${S2M_NODE_WITH_FETCH} ${CMAKE_CURRENT_SOURCE_DIR}/test_llm_fetch.mjs
                   $<TARGET_FILE:s2m_wasm> ${PROJECT_SOURCE_DIR})
  set_tests_properties(wasm_llm_fetch_node PROPERTIES TIMEOUT 60)
endif()
