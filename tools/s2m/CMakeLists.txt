# The s2m program. It links what the header-only library must not depend on (CLI11 here; an HTTP
# client later), and lands in <build>/bin/s2m.
add_executable(s2m_cli main.cpp cmd_info.cpp cmd_convert.cpp cmd_build_db.cpp cmd_path.cpp cmd_plan.cpp cmd_schedule.cpp
  data_files.cpp)
set_target_properties(s2m_cli PROPERTIES OUTPUT_NAME s2m RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(s2m_cli PRIVATE s2m::s2m nlohmann_json::nlohmann_json CLI11::CLI11)
target_compile_definitions(s2m_cli PRIVATE S2M_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
s2m_set_warnings(s2m_cli)
