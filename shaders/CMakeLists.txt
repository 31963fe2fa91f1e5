# Embeds every shader file into nlbt_shader_library, so the one GLSL source travels with the binary.
file(GLOB_RECURSE NLBT_SHADER_FILES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*.glsl ${CMAKE_CURRENT_SOURCE_DIR}/*.vert ${CMAKE_CURRENT_SOURCE_DIR}/*.frag
     ${CMAKE_CURRENT_SOURCE_DIR}/*.comp
     ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
set(abs_files "")
foreach(f IN LISTS NLBT_SHADER_FILES)
  list(APPEND abs_files ${CMAKE_CURRENT_SOURCE_DIR}/${f})
endforeach()
set(generated ${CMAKE_CURRENT_BINARY_DIR}/shader_library.cpp)
add_custom_command(
  OUTPUT ${generated}
  COMMAND ${CMAKE_COMMAND} -DBASE=${CMAKE_CURRENT_SOURCE_DIR} -DOUTPUT=${generated}
          "-DFILES=${NLBT_SHADER_FILES}" -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${abs_files} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding shaders"
  VERBATIM)
add_library(nlbt_shader_library STATIC ${generated})
target_compile_features(nlbt_shader_library PUBLIC cxx_std_20)
# The shared headers (shaders/shared/*.h, *.glsl) are also C++: the CPU includes the very math the GPU runs.
add_library(nlbt_shader_headers INTERFACE)
target_include_directories(nlbt_shader_headers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nlbt_shader_headers INTERFACE glm::glm)
