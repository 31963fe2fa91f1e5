# `cmake --install`: the public headers (include/nlbt), the library's static archives as exported, namespaced targets
# (nlbt::nlbt, nlbt::core, nlbt::vulkan, nlbt::gl, ...) and a package config with its version, so that an application
# needs find_package(nlbt) + target_link_libraries(app nlbt::nlbt) + #include <nlbt/nlbt.hpp>.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(NLBT_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/nlbt)
# Static archives carry their private dependencies as link-only entries of the export: every target they name is
# installed too (the shader library, the warning flags' interface target), and the config finds the packages.
set(nlbt_exported nlbt_api nlbt_core nlbt_backends nlbt_shader_library nlbt_warnings)
set_target_properties(nlbt_core PROPERTIES EXPORT_NAME core)
set_target_properties(nlbt_backends PROPERTIES EXPORT_NAME backends)
set_target_properties(nlbt_shader_library PROPERTIES EXPORT_NAME shader_library)
set_target_properties(nlbt_warnings PROPERTIES EXPORT_NAME warnings)
if(TARGET nlbt_vulkan)
  list(APPEND nlbt_exported nlbt_vulkan)
  set_target_properties(nlbt_vulkan PROPERTIES EXPORT_NAME vulkan)
endif()
if(TARGET nlbt_gl)
  list(APPEND nlbt_exported nlbt_gl)
  set_target_properties(nlbt_gl PROPERTIES EXPORT_NAME gl)
endif()

install(TARGETS ${nlbt_exported} EXPORT nlbtTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/nlbt DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROJECT_BINARY_DIR}/include/nlbt/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/nlbt)
install(EXPORT nlbtTargets NAMESPACE nlbt:: DESTINATION ${NLBT_INSTALL_CMAKEDIR})

set(NLBT_CONFIG_WITH_VULKAN ${NLBT_WITH_VULKAN})
set(NLBT_CONFIG_WITH_GL ${NLBT_WITH_GL})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/nlbtConfig.cmake.in
  ${PROJECT_BINARY_DIR}/nlbtConfig.cmake INSTALL_DESTINATION ${NLBT_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/nlbtConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/nlbtConfig.cmake ${PROJECT_BINARY_DIR}/nlbtConfigVersion.cmake
  DESTINATION ${NLBT_INSTALL_CMAKEDIR})
