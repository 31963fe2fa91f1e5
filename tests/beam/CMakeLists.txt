# Beam math (shaders/shared/beam_*.glsl compiled as C++): CPU property tests, no GPU. The million-case
# sweep is a skipped doctest case, registered separately under the ctest label `slow`.
nlbt_add_test(test_beam_math
  SOURCES beam_oracle.cpp beam_cases.cpp beam_param_test.cpp beam_geometry_test.cpp beam_bounds_test.cpp
          beam_mutation_test.cpp beam_overdraw_test.cpp beam_glsl_test.cpp beam_s3_refine_test.cpp ray_match_test.cpp
  LIBS nlbt_core)
add_test(NAME test_beam_math_slow COMMAND test_beam_math --no-skip --test-case=slow*)
set_tests_properties(test_beam_math_slow PROPERTIES LABELS slow
  ENVIRONMENT "NLBT_TEST_ARTIFACTS=${PROJECT_BINARY_DIR}/test-artifacts")
