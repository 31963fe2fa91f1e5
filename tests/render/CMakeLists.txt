# Image tests: each GPU backend against the Embree reference, and GL against Vulkan.
nlbt_add_test(test_render SOURCES render_test.cpp foreign_scene_test.cpp LIBS nlbt_app PER_BACKEND)
if(TARGET nlbt_gl AND TARGET nlbt_vulkan)
  nlbt_add_test(test_cross_backend SOURCES cross_backend_test.cpp LIBS nlbt_app)
endif()
