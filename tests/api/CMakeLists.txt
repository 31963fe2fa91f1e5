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
