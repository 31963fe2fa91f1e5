# Run by ctest (test_viewer.*): a screenshot of `nlbt view` against `nlbt render` of the same view, within 2/255.
file(MAKE_DIRECTORY ${OUT})
include(${CMAKE_CURRENT_LIST_DIR}/../consumer/run_common.cmake)
set(size --width 160 --height 120)
# A mirror scene: beam traced in the window, with the scene's own camera and no overlay.
run(${XVFB_RUN} -a -s "-screen 0 320x240x24" ${NLBT} view ${SCENE} --backend ${BACKEND} ${size} --bt-triangles 8
    --no-overlay --screenshot ${OUT}/window.png)
run(${NLBT} render ${SCENE} --backend ${BACKEND} ${size} --bt-triangles 8 --out ${OUT}/render.png)
run(${NLBT} compare ${OUT}/window.png ${OUT}/render.png --threshold 2 --json --diff ${OUT}/diff.png)
string(JSON fraction GET "${last_output}" fraction_over_threshold)
if(NOT fraction EQUAL 0)
  message(FATAL_ERROR "viewer: the window differs from nlbt render beyond 2/255 on a fraction ${fraction} of its "
                      "pixels (${OUT})")
endif()
# The overlay draws over the picture, and the window still opens and closes cleanly with it.
run(${XVFB_RUN} -a -s "-screen 0 320x240x24" ${NLBT} view ${SCENE} --backend ${BACKEND} ${size} --bt-triangles 8
    --screenshot ${OUT}/overlay.png --frames 3)
run(${NLBT} compare ${OUT}/overlay.png ${OUT}/window.png --threshold 2 --json)
string(JSON covered GET "${last_output}" fraction_over_threshold)
if(covered LESS 0.05)
  message(FATAL_ERROR "viewer: the overlay changed only a fraction ${covered} of the window (${OUT})")
endif()
