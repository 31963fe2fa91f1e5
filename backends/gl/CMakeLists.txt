# nlbt_gl: the OpenGL 4.5 core backend over EGL (its own target; only the factory and tests link it).
file(GLOB NLBT_GL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT NLBT_GL_SOURCES)
  return()
endif()
add_library(nlbt_gl STATIC ${NLBT_GL_SOURCES})
target_include_directories(nlbt_gl PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/..>)
target_link_libraries(nlbt_gl PUBLIC nlbt_core PRIVATE nlbt_warnings PkgConfig::EPOXY PkgConfig::EGL)
