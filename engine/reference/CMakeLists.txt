# nlbt_reference: the Embree ray tracer of the same scenes, the ground truth of the image tests.
file(GLOB NLBT_REFERENCE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT NLBT_REFERENCE_SOURCES)
  return()
endif()
add_library(nlbt_reference STATIC ${NLBT_REFERENCE_SOURCES})
target_include_directories(nlbt_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(nlbt_reference PUBLIC nlbt_core PRIVATE nlbt_warnings embree)
