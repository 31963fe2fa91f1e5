# Run by ctest (test_consumer): install nlbt, configure, build and run the consumer project against the install.
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR} ${ARTIFACTS})
include(${CMAKE_CURRENT_LIST_DIR}/run_common.cmake)
run(${CMAKE_COMMAND} --install ${NLBT_BUILD_DIR} --prefix ${WORK_DIR}/prefix)
# Only the install prefix: nothing of nlbt's source or build tree is on any path.
run(${CMAKE_COMMAND} -S ${PROJECT_DIR} -B ${WORK_DIR}/build -G ${GENERATOR} -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run(${WORK_DIR}/build/consumer ${ARTIFACTS})
