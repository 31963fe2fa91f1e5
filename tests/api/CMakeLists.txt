# The public API (include/nlbt) as an application uses it, on each backend, against the Embree reference; and the GL
# state an application finds after nlbt ran in its own context.
nlbt_add_test(test_api SOURCES api_test.cpp app_scene.cpp ../reference/test_scenes.cpp LIBS nlbt_api nlbt_reference
  PER_BACKEND)
target_include_directories(test_api PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../reference)
if(TARGET nlbt_gl)
  nlbt_add_test(test_gl_state SOURCES gl_state_test.cpp app_scene.cpp ../reference/test_scenes.cpp
    LIBS nlbt_api nlbt_reference PkgConfig::EGL PkgConfig::EPOXY LABELS gl)
  target_include_directories(test_gl_state PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../reference ${CMAKE_CURRENT_SOURCE_DIR}/../backend)
endif()

# render_to over the application's own device, command buffers and targets (its VkDevice, or its EGL context).
set(render_to_libs nlbt_api nlbt_reference nlbt_scenes)
set(render_to_defs "")
if(TARGET nlbt_vulkan)
  list(APPEND render_to_libs Vulkan::Vulkan)
  list(APPEND render_to_defs NLBT_TEST_VULKAN=1)
endif()
if(TARGET nlbt_gl)
  list(APPEND render_to_libs PkgConfig::EGL PkgConfig::EPOXY)
  list(APPEND render_to_defs NLBT_TEST_GL=1)
endif()
nlbt_add_test(test_render_to SOURCES render_to_test.cpp app_scene.cpp ../reference/test_scenes.cpp
  LIBS ${render_to_libs} PER_BACKEND)
target_include_directories(test_render_to PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../reference
  ${CMAKE_CURRENT_SOURCE_DIR}/../backend)
target_compile_definitions(test_render_to PRIVATE ${render_to_defs})
