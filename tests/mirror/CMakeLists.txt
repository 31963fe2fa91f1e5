# The mirror renderer end to end, each backend against the Embree reference.
nlbt_add_test(test_mirror SOURCES mirror_test.cpp ../reference/test_scenes.cpp
  LIBS nlbt_sample_scenes nlbt_reference PER_BACKEND)
target_include_directories(test_mirror PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../reference)
nlbt_add_test(test_multi_bounce SOURCES multi_bounce_test.cpp multi_bounce_scenes.cpp ../reference/test_scenes.cpp
  LIBS nlbt_reference PER_BACKEND)
target_include_directories(test_multi_bounce PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../reference)
if(TARGET nlbt_gl AND TARGET nlbt_vulkan)
  nlbt_add_test(test_mirror_cross SOURCES mirror_cross_test.cpp multi_bounce_scenes.cpp ../reference/test_scenes.cpp
    LIBS nlbt_sample_scenes nlbt_reference)
  target_include_directories(test_mirror_cross PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../reference)
endif()
# The pair pipeline's case compiles its compute shaders, which takes LLVM-based drivers minutes on a cold Mesa
# cache: it is skipped by default (doctest::skip) and runs as its own ctest entries labelled slow (ctest -L slow).
foreach(backend IN ITEMS gl vulkan)
  if(TEST test_mirror.${backend})
    get_test_property(test_mirror.${backend} ENVIRONMENT env)
    add_test(NAME test_mirror_pair.${backend} COMMAND test_mirror --no-skip "--test-case=the pair pipeline*")
    set_tests_properties(test_mirror_pair.${backend} PROPERTIES ENVIRONMENT "${env}" LABELS "slow;${backend}")
  endif()
endforeach()
# Depth 3 with Fresnel: tens of thousands of third-level beams, over a minute a backend on lavapipe (slow).
foreach(backend IN ITEMS gl vulkan)
  if(TEST test_multi_bounce.${backend})
    get_test_property(test_multi_bounce.${backend} ENVIRONMENT env)
    add_test(NAME test_fresnel_depth3.${backend} COMMAND test_multi_bounce --no-skip "--test-case=*Fresnel: depth 3*")
    set_tests_properties(test_fresnel_depth3.${backend} PROPERTIES ENVIRONMENT "${env}" LABELS "slow;${backend}")
  endif()
endforeach()
