# The installed package as an application outside the tree meets it: `cmake --install` into a fresh prefix, then
# tests/consumer/project configured against that prefix alone, built and run (its own Vulkan device and GL context).
add_test(NAME test_consumer COMMAND ${CMAKE_COMMAND}
  -DNLBT_BUILD_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
  -DPROJECT_DIR=${CMAKE_CURRENT_SOURCE_DIR}/project "-DGENERATOR=${CMAKE_GENERATOR}"
  -DARTIFACTS=${PROJECT_BINARY_DIR}/test-artifacts
  -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(test_consumer PROPERTIES ENVIRONMENT "EGL_PLATFORM=surfaceless" LABELS package)
# nlbt inside an engine's build (add_subdirectory): the library and the tool without Embree build, link and run.
add_test(NAME test_subdirectory COMMAND ${CMAKE_COMMAND}
  -DNLBT_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/subdirectory
  -DPROJECT_DIR=${CMAKE_CURRENT_SOURCE_DIR}/subdirectory "-DGENERATOR=${CMAKE_GENERATOR}"
  -P ${CMAKE_CURRENT_SOURCE_DIR}/run_subdirectory.cmake)
set_tests_properties(test_subdirectory PROPERTIES ENVIRONMENT "EGL_PLATFORM=surfaceless" LABELS package)
