# Sample programs, one per effect of the paper, and their scenes.
# nlbt_sample_scenes: the scenes built in code (Fig. 1's mirror teapot, ...), for samples and tests.
add_library(nlbt_sample_scenes STATIC
  mirror_teapot/creature.cpp
  mirror_teapot/dynamic_scene.cpp
  multi_bounce/two_teapots.cpp
  refraction/glass_sphere.cpp)
target_include_directories(nlbt_sample_scenes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nlbt_sample_scenes PUBLIC nlbt_core PRIVATE nlbt_warnings)

# The frame loop the sample programs share (options, frames, the Embree comparison, files).
add_library(nlbt_sample_app STATIC common/sample_app.cpp)
target_link_libraries(nlbt_sample_app PUBLIC nlbt_sample_scenes PRIVATE nlbt_app nlohmann_json::nlohmann_json nlbt_warnings)

# The Fig. 1 program: the mirror teapot beam traced on a GPU backend, optionally against the Embree reference.
add_executable(mirror_teapot mirror_teapot/main.cpp)
target_link_libraries(mirror_teapot PRIVATE nlbt_sample_app nlbt_warnings)

# The Fig. 8a program: two mirror teapots that see each other, beam traced to --max-depth levels.
add_executable(multi_bounce multi_bounce/main.cpp)
target_link_libraries(multi_bounce PRIVATE nlbt_sample_app nlbt_warnings)

# The Fig. 8b program: a glass sphere refracting the dynamic scene, into the glass and out again.
add_executable(refraction refraction/main.cpp)
target_link_libraries(refraction PRIVATE nlbt_sample_app nlbt_warnings)
