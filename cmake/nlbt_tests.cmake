# nlbt_add_test(NAME SOURCES a.cpp ... LIBS x y ... [PER_BACKEND] [LABELS l ...])
# Builds one doctest executable (with tests/support) and registers it with ctest. PER_BACKEND
# registers it once per built backend, as NAME.gl and NAME.vulkan, with NLBT_TEST_BACKEND set, so that
# every image test runs on every backend and a failure says which one.
function(nlbt_add_test name)
  cmake_parse_arguments(T "PER_BACKEND" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE nlbt_test_support ${T_LIBS} nlbt_warnings)
  set(env "NLBT_TEST_ARTIFACTS=${PROJECT_BINARY_DIR}/test-artifacts" "NLBT_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
          "EGL_PLATFORM=surfaceless" "ASAN_OPTIONS=detect_leaks=0")
  if(T_PER_BACKEND)
    foreach(backend IN ITEMS gl vulkan)
      if((backend STREQUAL "gl" AND TARGET nlbt_gl) OR (backend STREQUAL "vulkan" AND TARGET nlbt_vulkan))
        add_test(NAME ${name}.${backend} COMMAND ${name})
        set_tests_properties(${name}.${backend} PROPERTIES
          ENVIRONMENT "${env};NLBT_TEST_BACKEND=${backend}" LABELS "${T_LABELS};${backend}")
      endif()
    endforeach()
  else()
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "${env}" LABELS "${T_LABELS}")
  endif()
endfunction()

# nlbt_add_slow_case(NAME TEST PATTERN): the doctest cases of the per-backend test TEST matching PATTERN, skipped by
# default (doctest::skip), registered again as their own ctest entries NAME.gl / NAME.vulkan labelled slow
# (ctest -L slow; scripts/test leaves them out).
function(nlbt_add_slow_case name test pattern)
  foreach(backend IN ITEMS gl vulkan)
    if(TEST ${test}.${backend})
      get_test_property(${test}.${backend} ENVIRONMENT env)
      add_test(NAME ${name}.${backend} COMMAND ${test} --no-skip "--test-case=${pattern}")
      set_tests_properties(${name}.${backend} PROPERTIES ENVIRONMENT "${env}" LABELS "slow;${backend}")
    endif()
  endforeach()
endfunction()
