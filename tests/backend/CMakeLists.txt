# Backend tests. device_test is the shared conformance suite, run once per backend.
nlbt_add_test(test_device SOURCES device_test.cpp compute_test.cpp PER_BACKEND)

# Vulkan
if(TARGET nlbt_vulkan)
  nlbt_add_test(test_vulkan_device SOURCES vulkan_device_test.cpp vulkan_atlas_test.cpp LIBS nlbt_vulkan
                LABELS vulkan)
  # The embedding test is an application of its own: it calls Vulkan directly, through the loader.
  nlbt_add_test(test_vulkan_embedding SOURCES vulkan_embedding_test.cpp LIBS nlbt_vulkan Vulkan::Vulkan
                LABELS vulkan)
  # Broken environments: the executable is registered twice, once per way of breaking Vulkan.
  nlbt_add_test(test_vulkan_environment SOURCES vulkan_environment_test.cpp LIBS nlbt_vulkan LABELS vulkan)
  set_property(TEST test_vulkan_environment APPEND PROPERTY ENVIRONMENT
               "NLBT_VULKAN_BROKEN=no_layer" "VK_LAYER_PATH=${PROJECT_BINARY_DIR}/no-such-layer-dir")
  add_test(NAME test_vulkan_environment.no_driver COMMAND test_vulkan_environment)
  set_tests_properties(test_vulkan_environment.no_driver PROPERTIES LABELS vulkan ENVIRONMENT
                       "NLBT_VULKAN_BROKEN=no_driver;VK_ICD_FILENAMES=${PROJECT_BINARY_DIR}/no-such-icd.json")
endif()
# end Vulkan
# GL
if(TARGET nlbt_gl)
  nlbt_add_test(test_gl_device SOURCES gl_device_test.cpp gl_atlas_test.cpp gl_lifetime_test.cpp
                LIBS nlbt_gl nlbt_core LABELS gl)
  # The same binary on a driver stripped of the optional extensions (Mesa's override list).
  add_test(NAME test_gl_device.without_extensions
           COMMAND test_gl_device --no-skip "--test-case=gl: without GL_ARB_gl_spirv*")
  set_tests_properties(test_gl_device.without_extensions PROPERTIES LABELS gl ENVIRONMENT
    "EGL_PLATFORM=surfaceless;MESA_EXTENSION_OVERRIDE=-GL_ARB_gl_spirv -GL_ARB_pipeline_statistics_query;NLBT_TEST_ARTIFACTS=${PROJECT_BINARY_DIR}/test-artifacts")
  nlbt_add_test(test_gl_embedding SOURCES gl_embedding_test.cpp
                LIBS nlbt_gl nlbt_core PkgConfig::EGL PkgConfig::EPOXY LABELS gl)
endif()
