# cmake --install puts the headers and a package config so that another project can say
#   find_package(story2motion CONFIG REQUIRED)  ->  target_link_libraries(app PRIVATE s2m::s2m)
include(CMakePackageConfigHelpers)
install(DIRECTORY include/s2m TYPE INCLUDE)
install(TARGETS s2m EXPORT story2motionTargets)
install(EXPORT story2motionTargets NAMESPACE s2m:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/story2motion)
configure_package_config_file(cmake/story2motionConfig.cmake.in
  ${PROJECT_BINARY_DIR}/story2motionConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/story2motion)
# A header-only library has no architecture: any compatible version of it works anywhere.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/story2motionConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/story2motionConfig.cmake
              ${PROJECT_BINARY_DIR}/story2motionConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/story2motion)
if(TARGET s2m_cli)
  install(TARGETS s2m_cli RUNTIME)
endif()
# The built-in data the program and the web demo use (see data/README.md for licenses).
install(FILES data/default.s2mdb data/lexicon.s2mlex data/default_scene.json data/README.md
        DESTINATION ${CMAKE_INSTALL_DATADIR}/story2motion)
