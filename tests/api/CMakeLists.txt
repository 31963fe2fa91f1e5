# The public API (include/nlbt) as an application uses it, on each backend, against the Embree reference.
nlbt_add_test(test_api SOURCES api_test.cpp ../reference/test_scenes.cpp LIBS nlbt_api nlbt_reference PER_BACKEND)
target_include_directories(test_api PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../reference)
