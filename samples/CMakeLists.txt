# Sample programs, one per effect of the paper (their scenes live in scenes/, nlbt_scenes).

# The frame loop the sample programs share (options, frames, the Embree comparison, files).
add_library(nlbt_sample_app STATIC common/sample_app.cpp)
target_include_directories(nlbt_sample_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nlbt_sample_app PUBLIC nlbt_scenes PRIVATE nlbt_app nlohmann_json::nlohmann_json nlbt_warnings)

# The Fig. 1 program: the mirror teapot beam traced on a GPU backend, optionally against the Embree reference.
add_executable(mirror_teapot mirror_teapot/main.cpp)
target_link_libraries(mirror_teapot PRIVATE nlbt_sample_app nlbt_warnings)

# The Fig. 8a program: two mirror teapots that see each other, beam traced to --max-depth levels.
add_executable(multi_bounce multi_bounce/main.cpp)
target_link_libraries(multi_bounce PRIVATE nlbt_sample_app nlbt_warnings)

# The Fig. 8b program: a glass sphere refracting the dynamic scene, into the glass and out again.
add_executable(refraction refraction/main.cpp)
target_link_libraries(refraction PRIVATE nlbt_sample_app nlbt_warnings)

# The embedding sample: a minimal GL "engine" that draws its own scene and calls nlbt (public API only) for its mirror.
if(TARGET nlbt_gl)
  add_executable(embed_gl embed_gl/main.cpp)
  target_link_libraries(embed_gl PRIVATE nlbt::nlbt PkgConfig::EPOXY PkgConfig::EGL nlbt_warnings)
endif()
