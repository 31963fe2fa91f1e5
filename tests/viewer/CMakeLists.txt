# `nlbt view` under a virtual X server (xvfb-run): the window's picture equals `nlbt render` of the same view.
if(TARGET nlbt_viewer)
  find_program(XVFB_RUN xvfb-run)
  if(NOT XVFB_RUN)
    message(FATAL_ERROR "the viewer's test needs xvfb-run (Debian: xvfb), or configure with -DNLBT_WITH_VIEWER=OFF")
  endif()
  foreach(backend IN ITEMS gl vulkan)
    if((backend STREQUAL "gl" AND TARGET nlbt_gl) OR (backend STREQUAL "vulkan" AND TARGET nlbt_vulkan))
      add_test(NAME test_viewer.${backend} COMMAND ${CMAKE_COMMAND} -DNLBT=$<TARGET_FILE:nlbt> -DXVFB_RUN=${XVFB_RUN}
        -DBACKEND=${backend} -DSCENE=${PROJECT_SOURCE_DIR}/tests/data/gltf/mirror_plane.gltf
        -DOUT=${PROJECT_BINARY_DIR}/test-artifacts/viewer.${backend} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_viewer.cmake)
      set_tests_properties(test_viewer.${backend} PROPERTIES LABELS "viewer;${backend}"
        ENVIRONMENT "EGL_PLATFORM=surfaceless")
    endif()
  endforeach()
endif()
