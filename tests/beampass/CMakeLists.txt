# The beam pass on the GPU (engine/beam): per backend, and one binary that compares GL with Vulkan.
# Random cases come from tests/beam's generator. Larger sweeps are skipped doctest cases, registered
# separately under the ctest label `slow`.
set(cases beampass_cases.cpp ../beam/beam_cases.cpp ../beam/beam_oracle.cpp)
nlbt_add_test(test_beampass SOURCES beam_pass_test.cpp beam_sweep_test.cpp ${cases} LIBS nlbt_core PER_BACKEND)
target_include_directories(test_beampass PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../beam)
foreach(backend IN ITEMS gl vulkan)
  if(TEST test_beampass.${backend})
    add_test(NAME test_beampass_slow.${backend} COMMAND test_beampass --no-skip --test-case=slow*)
    set_tests_properties(test_beampass_slow.${backend} PROPERTIES LABELS "slow;${backend}" ENVIRONMENT
      "NLBT_TEST_ARTIFACTS=${PROJECT_BINARY_DIR}/test-artifacts;NLBT_SOURCE_DIR=${PROJECT_SOURCE_DIR};EGL_PLATFORM=surfaceless;NLBT_TEST_BACKEND=${backend}")
  endif()
endforeach()
if(TARGET nlbt_gl AND TARGET nlbt_vulkan)
  nlbt_add_test(test_beampass_cross SOURCES beam_cross_backend_test.cpp ${cases} LIBS nlbt_core)
  target_include_directories(test_beampass_cross PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../beam)
endif()
