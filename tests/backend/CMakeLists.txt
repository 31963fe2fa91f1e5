# Backend tests. device_test is the shared conformance suite, run once per backend.
nlbt_add_test(test_device SOURCES device_test.cpp PER_BACKEND)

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
