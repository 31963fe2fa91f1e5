# The engine core: no GL or Vulkan header anywhere below this folder.
# Sources are globbed per stage folder so the pipeline of the method reads off the tree.
file(GLOB NLBT_CORE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/scene/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/device/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/shader/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/render/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/bt/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/beam/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/beam_tree/*.cpp)
add_library(nlbt_core STATIC ${NLBT_CORE_SOURCES})
# include/nlbt: the public API; engine/: the private headers, for the library's own targets and tests only.
configure_file(${PROJECT_SOURCE_DIR}/include/nlbt/version.hpp.in ${PROJECT_BINARY_DIR}/include/nlbt/version.hpp @ONLY)
target_include_directories(nlbt_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include> $<INSTALL_INTERFACE:include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(nlbt_core
  PUBLIC glm::glm $<BUILD_INTERFACE:nlbt_shader_headers>
  PRIVATE nlbt_warnings nlbt_shader_library TinyGLTF::TinyGLTF PkgConfig::STB
          glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits
          OpenMeshCore OpenMeshTools nlohmann_json::nlohmann_json meshoptimizer::meshoptimizer)
