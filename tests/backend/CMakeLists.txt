# Backend tests: the device interface on each backend.

# GL
if(TARGET nlbt_gl)
  nlbt_add_test(test_gl_device SOURCES gl_device_test.cpp gl_atlas_test.cpp LIBS nlbt_gl nlbt_core LABELS gl)
  nlbt_add_test(test_gl_embedding SOURCES gl_embedding_test.cpp
                LIBS nlbt_gl nlbt_core PkgConfig::EGL PkgConfig::EPOXY LABELS gl)
endif()
