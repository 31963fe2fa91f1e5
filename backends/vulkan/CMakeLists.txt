# nlbt_vulkan: the Vulkan backend (its own target; only the factory and tests link it).
# libvulkan is opened at run time (vulkan_loader.cpp), so a machine without it gets an error message
# rather than a program that does not start; only the headers are needed to build.
file(GLOB NLBT_VULKAN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT NLBT_VULKAN_SOURCES)
  return()
endif()
add_library(nlbt_vulkan STATIC ${NLBT_VULKAN_SOURCES})
target_include_directories(nlbt_vulkan PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/..>)
target_compile_definitions(nlbt_vulkan PRIVATE VK_NO_PROTOTYPES)
target_link_libraries(nlbt_vulkan PUBLIC nlbt_core Vulkan::Headers PRIVATE nlbt_warnings ${CMAKE_DL_LIBS})
