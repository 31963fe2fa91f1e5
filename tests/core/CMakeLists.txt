nlbt_add_test(test_core SOURCES image_test.cpp shader_compiler_test.cpp LIBS nlbt_core)
