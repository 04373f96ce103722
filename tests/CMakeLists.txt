# Test suites mirror include/s2m/: one doctest executable per folder, discovered by ctest.
# Built natively and, for the portable suites, with Emscripten and run under node (scripts/test.sh).

add_library(s2m_test_main STATIC main.cpp)
target_link_libraries(s2m_test_main PUBLIC s2m::s2m doctest::doctest)
target_compile_definitions(s2m_test_main PUBLIC
  S2M_FIXTURES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
  S2M_SHARED_DIR="${S2M_SHARED_DIR}"
  S2M_UNPACK_DIR="${CMAKE_BINARY_DIR}/data")
if(EMSCRIPTEN)
  # Colour codes break doctest_discover_tests' parsing of the listing.
  target_compile_definitions(s2m_test_main PUBLIC DOCTEST_CONFIG_COLORS_NONE)
endif()
s2m_set_warnings(s2m_test_main)

# s2m_add_test_suite(NAME SOURCES... [PROPERTIES ...])
function(s2m_add_test_suite name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PROPERTIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE s2m_test_main nlohmann_json::nlohmann_json)
  s2m_set_warnings(${name})
  if(EMSCRIPTEN)
    # Node with the real file system, so fixtures and unpacked takes are read as files.
    target_link_options(${name} PRIVATE -sNODERAWFS=1 -sALLOW_MEMORY_GROWTH=1 -sEXIT_RUNTIME=1
                                        -sTOTAL_STACK=1048576)
  endif()
  doctest_discover_tests(${name} TEST_PREFIX "${name}:" PROPERTIES ${ARG_PROPERTIES}
)
endfunction()

s2m_add_test_suite(test_core SOURCES
  core/test_euler.cpp core/test_rotation6d.cpp core/test_quaternion.cpp core/test_skeleton.cpp
  core/test_forward_kinematics.cpp core/test_character_frame.cpp core/test_two_bone_ik.cpp)

s2m_add_test_suite(test_io SOURCES
  io/test_bvh_reader.cpp io/test_bvh_writer.cpp io/test_bvh_malformed.cpp io/test_numbers.cpp io/test_scene.cpp io/test_schedule.cpp io/test_trajectory.cpp
  io/test_gltf_writer.cpp)

s2m_add_test_suite(test_features SOURCES features/test_features.cpp features/test_pose_window_encoder.cpp)

s2m_add_test_suite(test_path SOURCES path/test_curve.cpp path/test_planner.cpp)

s2m_add_test_suite(test_schedule SOURCES schedule/test_timeline.cpp schedule/test_manner.cpp
  schedule/test_rule_scheduler.cpp schedule/test_llm_scheduler.cpp)

s2m_add_test_suite(test_db SOURCES db/test_database.cpp)

s2m_add_test_suite(test_match SOURCES match/test_brute_force.cpp match/test_indices.cpp match/test_match_database.cpp)

s2m_add_test_suite(test_text SOURCES text/test_lexicon.cpp text/test_lexical_encoder.cpp text/test_wordpiece.cpp text/test_bert_encoder.cpp)

s2m_add_test_suite(test_retrieve SOURCES retrieve/test_text_match.cpp retrieve/test_motion_matcher.cpp
  retrieve/test_candidates.cpp retrieve/test_timeline_retrieval.cpp retrieve/test_polyline_target.cpp)

s2m_add_test_suite(test_blend SOURCES blend/test_inertialization.cpp blend/test_pmt_transition.cpp)

s2m_add_test_suite(test_metrics SOURCES metrics/test_quality.cpp)

s2m_add_test_suite(test_pipeline SOURCES pipeline/test_pipeline.cpp pipeline/test_transition_queue.cpp)

s2m_add_test_suite(test_nn SOURCES nn/test_kernels.cpp nn/test_safetensors.cpp nn/test_pmt.cpp)

# Real motion capture: the Bandai archives are unpacked into the build tree once (ctest fixtures),
# then every take is read. Skips cleanly when ../shared is not there.
foreach(n 1 2)
  add_test(NAME unpack_ds${n} COMMAND ${CMAKE_COMMAND} -DARCHIVE=${S2M_SHARED_DIR}/data/bandai/ds${n}.tar.xz
           -DDEST=${CMAKE_BINARY_DIR}/data/ds${n} -P ${CMAKE_CURRENT_SOURCE_DIR}/unpack.cmake)
  # One fixture name for everything the real-data suite needs (a list would be flattened on its way
  # through doctest_discover_tests' PROPERTIES).
  set_tests_properties(unpack_ds${n} PROPERTIES FIXTURES_SETUP "ds${n};realdata" TIMEOUT 600)
endforeach()
s2m_add_test_suite(test_realdata SOURCES io/test_bvh_realdata.cpp db/test_database_realdata.cpp
  match/test_match_realdata.cpp features/test_pose_window_encoder_realdata.cpp
  PROPERTIES FIXTURES_REQUIRED realdata TIMEOUT 900 LABELS realdata)

if(TARGET s2m_cli AND NOT EMSCRIPTEN)
  add_subdirectory(cli)
endif()
