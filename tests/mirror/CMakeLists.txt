# The mirror renderer end to end, each backend against the Embree reference.
nlbt_add_test(test_mirror SOURCES mirror_test.cpp ../reference/test_scenes.cpp
  LIBS nlbt_scenes nlbt_reference PER_BACKEND)
target_include_directories(test_mirror PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../reference)
nlbt_add_test(test_multi_bounce SOURCES multi_bounce_test.cpp multi_bounce_scenes.cpp ../reference/test_scenes.cpp
  LIBS nlbt_reference PER_BACKEND)
target_include_directories(test_multi_bounce PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../reference)
nlbt_add_test(test_bump_mirror SOURCES bump_mirror_test.cpp multi_bounce_scenes.cpp ../reference/test_scenes.cpp
  LIBS nlbt_reference PER_BACKEND)
target_include_directories(test_bump_mirror PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../reference)
# Shadows of a directional light: the shadow map against the reference's shadow rays.
nlbt_add_test(test_shadows SOURCES shadow_test.cpp multi_bounce_scenes.cpp ../reference/test_scenes.cpp
  LIBS nlbt_reference PER_BACKEND)
target_include_directories(test_shadows PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../reference)
# Caustics and shadows through refractors: light beams' photons against the reference's.
nlbt_add_test(test_caustics SOURCES caustics_test.cpp ../reference/test_scenes.cpp
  LIBS nlbt_scenes nlbt_reference PER_BACKEND)
target_include_directories(test_caustics PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../reference)
# The dynamic interface (Fig. 9): the lake's moving water against Embree.
nlbt_add_test(test_lake SOURCES lake_test.cpp LIBS nlbt_scenes nlbt_reference PER_BACKEND)
if(TARGET nlbt_gl AND TARGET nlbt_vulkan)
  nlbt_add_test(test_mirror_cross SOURCES mirror_cross_test.cpp multi_bounce_scenes.cpp ../reference/test_scenes.cpp
    LIBS nlbt_scenes nlbt_reference)
  target_include_directories(test_mirror_cross PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../reference)
endif()
# The pair pipeline's case compiles its compute shaders, which takes LLVM-based drivers minutes on a cold Mesa
# cache; depth 3 with Fresnel renders tens of thousands of third-level beams, over a minute a backend on lavapipe.
nlbt_add_slow_case(test_mirror_pair test_mirror "the pair pipeline*")
nlbt_add_slow_case(test_fresnel_depth3 test_multi_bounce "*Fresnel: depth 3*")
