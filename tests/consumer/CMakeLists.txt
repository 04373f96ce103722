# A separate project that uses an installed story2motion, as a user's engine would.
cmake_minimum_required(VERSION 3.21)
project(s2m_consumer LANGUAGES CXX)
find_package(story2motion CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE s2m::s2m)
