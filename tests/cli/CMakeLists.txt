# Tests of the s2m program as a user runs it: exit status, `error: WHERE: WHAT`, no partial files.
set(S2M_BIN $<TARGET_FILE:s2m_cli>)
set(CLI_SH ${CMAKE_CURRENT_SOURCE_DIR}/cli_tests.sh)
set(CLI_WORK ${CMAKE_BINARY_DIR}/cli_work)
foreach(t usage info malformed convert_fixtures)
  add_test(NAME cli_${t} COMMAND bash ${CLI_SH} ${t} ${S2M_BIN} ${CLI_WORK}/${t} ${PROJECT_SOURCE_DIR}/tests/fixtures)
endforeach()
add_test(NAME cli_build_db COMMAND bash ${CLI_SH} build_db ${S2M_BIN} ${CLI_WORK}/build_db
         ${PROJECT_SOURCE_DIR}/tests/fixtures ${S2M_SHARED_DIR}/data/cmu-sample)
# Converts every ds1 take and the CMU takes with the program; test_io_realdata then checks the
# outputs' FK against the inputs.
add_test(NAME cli_convert_realdata COMMAND bash ${CLI_SH} convert_realdata ${S2M_BIN}
         ${CMAKE_BINARY_DIR}/converted ${CMAKE_BINARY_DIR}/data/ds1 ${S2M_SHARED_DIR}/data/cmu-sample)
set_tests_properties(cli_convert_realdata PROPERTIES FIXTURES_REQUIRED ds1 FIXTURES_SETUP realdata TIMEOUT 600)
# build-db --learned-encoder on Bandai takes (the committed encoder reads the Bandai joints).
add_test(NAME cli_build_db_learned COMMAND bash ${CLI_SH} build_db_learned ${S2M_BIN} ${CLI_WORK}/build_db_learned
         ${CMAKE_BINARY_DIR}/data/ds1 ${PROJECT_SOURCE_DIR}/data ${S2M_SHARED_DIR}/data/cmu-sample)
set_tests_properties(cli_build_db_learned PROPERTIES FIXTURES_REQUIRED ds1 TIMEOUT 300)

# s2m path: the default scene, scene files, usage and every malformed scene fixture.
foreach(t path_default path_scene path_usage path_malformed)
  add_test(NAME cli_${t} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/path_tests.sh ${t} ${S2M_BIN} ${CLI_WORK}/${t}
           ${PROJECT_SOURCE_DIR}/tests/fixtures)
endforeach()

# s2m plan and s2m schedule: the default story on the default scene with the default database; errors.
foreach(t plan_default_story plan_errors schedule_default schedule_errors schedule_llm)
  add_test(NAME cli_${t} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plan_tests.sh ${t} ${S2M_BIN} ${CLI_WORK}/${t}
           ${PROJECT_SOURCE_DIR}/tests/fixtures)
endforeach()

# s2m follow: a trajectory file to BVH and report with the default database; errors.
foreach(t follow_basic follow_errors)
  add_test(NAME cli_${t} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/follow_tests.sh ${t} ${S2M_BIN} ${CLI_WORK}/${t})
endforeach()

# s2m convert to .glb: the Khronos validator on the fixtures and CMU takes (0 errors), Blender's importer
# (an armature with a bone per joint, an action over every frame).
foreach(t gltf_validate gltf_blender)
  add_test(NAME cli_${t} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gltf_tests.sh ${t} ${S2M_BIN} ${CLI_WORK}/${t}
           ${PROJECT_SOURCE_DIR}/tests/fixtures ${S2M_SHARED_DIR}/data/cmu-sample)
endforeach()
set_tests_properties(cli_gltf_blender PROPERTIES TIMEOUT 300)

# s2m generate: the built-in defaults, the report's invariants, determinism, bad input, batch mode.
foreach(t generate_default generate_errors generate_batch inbetween)
  add_test(NAME cli_${t} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/generate_tests.sh ${t} ${S2M_BIN} ${CLI_WORK}/${t})
endforeach()
set_tests_properties(cli_generate_default cli_generate_batch PROPERTIES TIMEOUT 300)
