# The mirror renderer end to end, each backend against the Embree reference.
nlbt_add_test(test_mirror SOURCES mirror_test.cpp ../reference/test_scenes.cpp
  LIBS nlbt_sample_scenes nlbt_reference PER_BACKEND)
target_include_directories(test_mirror PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../reference)
if(TARGET nlbt_gl AND TARGET nlbt_vulkan)
  nlbt_add_test(test_mirror_cross SOURCES mirror_cross_test.cpp LIBS nlbt_sample_scenes)
endif()
