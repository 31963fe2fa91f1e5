# Reference tracer tests: known answers from scenes built in code (no GPU involved).
nlbt_add_test(test_reference
  SOURCES test_scenes.cpp geometry_test.cpp shading_test.cpp texture_test.cpp specular_test.cpp caustics_test.cpp
  LIBS nlbt_reference)
