# Backend tests. device_test is the shared conformance suite, run once per backend.
nlbt_add_test(test_device SOURCES device_test.cpp PER_BACKEND)

# GL
if(TARGET nlbt_gl)
  nlbt_add_test(test_gl_device SOURCES gl_device_test.cpp gl_atlas_test.cpp LIBS nlbt_gl nlbt_core LABELS gl)
  nlbt_add_test(test_gl_embedding SOURCES gl_embedding_test.cpp
                LIBS nlbt_gl nlbt_core PkgConfig::EGL PkgConfig::EPOXY LABELS gl)
endif()
