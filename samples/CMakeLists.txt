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

# The Fig. 7 program: a bump-mapped mirror, its beams perturbed per texel by the normal map.
add_executable(bump_mirror bump_mirror/main.cpp)
target_link_libraries(bump_mirror PRIVATE nlbt_sample_app nlbt_warnings)

# The Fig. 9 program: a waving lake that reflects and refracts, its BT mesh moving with the water.
add_executable(lake lake/main.cpp)
target_link_libraries(lake PRIVATE nlbt_sample_app nlbt_warnings)

# The embedding sample: a minimal GL "engine" that draws its own scene and calls nlbt (public API only) for its mirror.
if(TARGET nlbt_gl)
  add_executable(embed_gl embed_gl/main.cpp)
  target_link_libraries(embed_gl PRIVATE nlbt::nlbt PkgConfig::EPOXY PkgConfig::EGL nlbt_warnings)
endif()

# The Vulkan embedding sample: a minimal Vulkan "engine" that records nlbt into its own command buffers and targets
# (two frames in flight) and draws its own objects over nlbt's picture with nlbt's depth. Its shaders are compiled
# to SPIR-V at build time (glslang-tools), as an engine compiles its own.
if(TARGET nlbt_vulkan)
  find_program(NLBT_GLSLANG_VALIDATOR glslangValidator REQUIRED)
  set(embed_vulkan_gen ${CMAKE_CURRENT_BINARY_DIR}/embed_vulkan_shaders)
  set(embed_vulkan_headers "")
  foreach(stage vert frag)
    string(SUBSTRING ${stage} 0 1 first)
    string(TOUPPER ${first} first)
    string(SUBSTRING ${stage} 1 -1 rest)
    set(header ${embed_vulkan_gen}/marker_${stage}.h)
    add_custom_command(
      OUTPUT ${header}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${embed_vulkan_gen}
      COMMAND ${NLBT_GLSLANG_VALIDATOR} -V --quiet --vn kMarker${first}${rest}
              ${CMAKE_CURRENT_SOURCE_DIR}/embed_vulkan/marker.${stage} -o ${header}
      DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/embed_vulkan/marker.${stage}
      COMMENT "Compiling embed_vulkan/marker.${stage}"
      VERBATIM)
    list(APPEND embed_vulkan_headers ${header})
  endforeach()
  add_executable(embed_vulkan embed_vulkan/main.cpp ${embed_vulkan_headers})
  target_include_directories(embed_vulkan PRIVATE ${embed_vulkan_gen})
  target_link_libraries(embed_vulkan PRIVATE nlbt::nlbt Vulkan::Vulkan nlbt_warnings)
endif()
