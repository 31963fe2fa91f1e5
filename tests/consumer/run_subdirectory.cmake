# Run by ctest (test_subdirectory): build nlbt inside an engine's project, run the engine's application and the tool.
file(REMOVE_RECURSE ${WORK_DIR})
include(${CMAKE_CURRENT_LIST_DIR}/run_common.cmake)
run(${CMAKE_COMMAND} -S ${PROJECT_DIR} -B ${WORK_DIR} -G ${GENERATOR} -DCMAKE_BUILD_TYPE=Release
    -DNLBT_SOURCE_DIR=${NLBT_SOURCE_DIR})
run(${CMAKE_COMMAND} --build ${WORK_DIR} --target consumer nlbt)
run(${WORK_DIR}/consumer)
# The tool without Embree: GPU renders work, the reference is a clear runtime error (exit 1).
run(${WORK_DIR}/nlbt/cli/nlbt render ${NLBT_SOURCE_DIR}/tests/data/gltf/mirror_plane.gltf --backend vulkan
    --width 32 --height 24 --out ${WORK_DIR}/mirror.png)
execute_process(COMMAND ${WORK_DIR}/nlbt/cli/nlbt render ${NLBT_SOURCE_DIR}/tests/data/gltf/mirror_plane.gltf
                --backend embree --width 32 --height 24 --out ${WORK_DIR}/ref.png
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "built without it \\(NLBT_WITH_EMBREE=OFF\\)" OR EXISTS ${WORK_DIR}/ref.png)
  message(FATAL_ERROR "subdirectory: --backend embree without Embree gave exit ${rc}: ${err}")
endif()
