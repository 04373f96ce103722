# Evaluation programs (not installed): each reproduces a README table.
add_executable(s2m_eval_follow eval_follow.cpp)
set_target_properties(s2m_eval_follow PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(s2m_eval_follow PRIVATE s2m::s2m nlohmann_json::nlohmann_json CLI11::CLI11)
s2m_set_warnings(s2m_eval_follow)
