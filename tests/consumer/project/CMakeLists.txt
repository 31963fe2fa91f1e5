# An application outside nlbt's tree, configured against an installed nlbt: find_package, one target, one header.
cmake_minimum_required(VERSION 3.25)
project(nlbt_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(nlbt 0.1 REQUIRED)
# The application's own API objects: a Vulkan instance and device, an EGL context.
find_package(Vulkan REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(APP_EGL REQUIRED IMPORTED_TARGET egl)

add_executable(consumer main.cpp)
target_compile_options(consumer PRIVATE -Wall -Wextra -Wno-missing-field-initializers -Werror)
target_link_libraries(consumer PRIVATE nlbt::nlbt Vulkan::Vulkan PkgConfig::APP_EGL)
