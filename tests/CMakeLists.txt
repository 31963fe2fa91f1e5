# Tests: doctest executables registered with ctest. Image tests run once per backend.
include(${PROJECT_SOURCE_DIR}/cmake/nlbt_tests.cmake)
add_subdirectory(support)
foreach(area core scene reference backend render api consumer viewer cli beam beampass bt beam_tree mirror samples)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
