# nlbt_scenes: the built-in scenes made in code (the Newell teapot, the Fig. 1 mirror teapot scene, Fig. 8a's two
# teapots, Fig. 8b's glass sphere), shared by the tool, the samples and the tests. Included as "scenes/<name>.hpp".
file(GLOB NLBT_SCENE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(nlbt_scenes STATIC ${NLBT_SCENE_SOURCES})
target_include_directories(nlbt_scenes PUBLIC ${PROJECT_SOURCE_DIR})
# Data that no package provides (the Newell teapot), included as C++ initialisers.
target_include_directories(nlbt_scenes PRIVATE ${PROJECT_SOURCE_DIR}/third_party)
target_link_libraries(nlbt_scenes PUBLIC nlbt_core PRIVATE nlbt_warnings)
