# nlbt_viewer: `nlbt view`, a GLFW window with a Dear ImGui overlay (both from Debian: libglfw3-dev, libimgui-dev).
add_library(nlbt_viewer STATIC viewer.cpp)
target_include_directories(nlbt_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nlbt_viewer PRIVATE nlbt_app nlbt_scenes nlbt_warnings glfw PkgConfig::IMGUI PkgConfig::EPOXY)
# --backend vulkan: the viewer's own device and swapchain (ImGui's Vulkan backend is in Debian's libimgui.a).
if(TARGET nlbt_vulkan)
  target_sources(nlbt_viewer PRIVATE vulkan_window.cpp)
  target_link_libraries(nlbt_viewer PRIVATE Vulkan::Vulkan)
  target_compile_definitions(nlbt_viewer PRIVATE NLBT_VIEWER_VULKAN=1)
endif()
