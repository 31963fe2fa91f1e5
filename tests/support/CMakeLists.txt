# nlbt_test_support: doctest main, backend selection, image expectations.
add_library(nlbt_test_support STATIC test_support.cpp doctest_main.cpp)
target_include_directories(nlbt_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nlbt_test_support PUBLIC nlbt_backends doctest::doctest PRIVATE nlbt_warnings)
