# The nlbt command-line tool, and nlbt_app: the render job it shares with the samples and the image tests. Without
# Embree (NLBT_WITH_EMBREE=OFF) the tool builds too; what needs the reference (--backend embree, --compare, bench's
# reference timing) is then a clear error.
add_library(nlbt_app STATIC render_job.cpp args.cpp beam_case_file.cpp plot.cpp beam_commands.cpp beam_options.cpp
  bench_command.cpp mirror_bench.cpp mirror_compare.cpp progress.cpp beam_stats_json.cpp)
target_include_directories(nlbt_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nlbt_app PUBLIC nlbt_api nlbt_backends nlohmann_json::nlohmann_json
  PRIVATE nlbt_warnings nlbt_scenes)
if(TARGET nlbt_reference)
  target_link_libraries(nlbt_app PUBLIC nlbt_reference)
  target_compile_definitions(nlbt_app PRIVATE NLBT_HAVE_EMBREE=1)
endif()

add_executable(nlbt main.cpp)
target_link_libraries(nlbt PRIVATE nlbt_app nlohmann_json::nlohmann_json nlbt_warnings)
if(TARGET nlbt_viewer)
  target_link_libraries(nlbt PRIVATE nlbt_viewer)
  target_compile_definitions(nlbt PRIVATE NLBT_HAVE_VIEWER=1)
endif()
