# nlbt_vulkan: the Vulkan backend (its own target; only the factory and tests link it).
file(GLOB NLBT_VULKAN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT NLBT_VULKAN_SOURCES)
  return()
endif()
add_library(nlbt_vulkan STATIC ${NLBT_VULKAN_SOURCES})
target_include_directories(nlbt_vulkan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(nlbt_vulkan PUBLIC nlbt_core Vulkan::Vulkan PRIVATE nlbt_warnings)
