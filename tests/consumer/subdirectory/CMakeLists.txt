# An engine that builds nlbt inside its own build (add_subdirectory): by default the library alone; here with the tool
# too and without Embree, the configurations an engine is likely to pick. The application is the consumer's.
cmake_minimum_required(VERSION 3.25)
project(nlbt_engine LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)

set(NLBT_BUILD_TOOLS ON CACHE BOOL "" FORCE)
add_subdirectory(${NLBT_SOURCE_DIR} nlbt)
foreach(off NLBT_WITH_EMBREE NLBT_BUILD_SAMPLES NLBT_BUILD_TESTS NLBT_INSTALL)
  if(${off})
    message(FATAL_ERROR "${off} is on in an add_subdirectory build")
  endif()
endforeach()

find_package(Vulkan REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(APP_EGL REQUIRED IMPORTED_TARGET egl)
add_executable(consumer ${CMAKE_CURRENT_SOURCE_DIR}/../project/main.cpp)
target_link_libraries(consumer PRIVATE nlbt::nlbt Vulkan::Vulkan PkgConfig::APP_EGL)
