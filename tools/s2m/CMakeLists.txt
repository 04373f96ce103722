# The s2m program. It links what the header-only library must not depend on (CLI11 here; an HTTP
# client later), and lands in <build>/bin/s2m.
add_executable(s2m_cli main.cpp cmd_info.cpp cmd_convert.cpp cmd_build_db.cpp cmd_path.cpp cmd_plan.cpp cmd_schedule.cpp cmd_follow.cpp cmd_generate.cpp cmd_inbetween.cpp
  cli_input.cpp data_files.cpp http_transport.cpp)
set_target_properties(s2m_cli PROPERTIES OUTPUT_NAME s2m RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPPHTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)   # Debian's libcpp-httplib-dev (with TLS)
target_link_libraries(s2m_cli PRIVATE s2m::s2m nlohmann_json::nlohmann_json CLI11::CLI11 PkgConfig::CPPHTTPLIB)
target_compile_definitions(s2m_cli PRIVATE S2M_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
s2m_set_warnings(s2m_cli)
