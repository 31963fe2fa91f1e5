# The sample programs and the mirror paths of the nlbt tool, run as a user would.
# test_mirror_args: bad arguments of mirror_teapot, nlbt render and nlbt bench (exit 2, one line, no output).
nlbt_add_test(test_mirror_args SOURCES mirror_args_test.cpp)
target_compile_definitions(test_mirror_args PRIVATE NLBT_EXE="$<TARGET_FILE:nlbt>"
                                                    MIRROR_TEAPOT_EXE="$<TARGET_FILE:mirror_teapot>")
add_dependencies(test_mirror_args nlbt mirror_teapot)

# test_mirror_compare: the Fig. 1 comparison's statistics, error map and reference mask.
nlbt_add_test(test_mirror_compare SOURCES mirror_compare_test.cpp LIBS nlbt_app)

# test_mirror_end_to_end: mirror_teapot --compare, nlbt bench --scene teapot and nlbt render of a mirror scene,
# small, on each backend.
nlbt_add_test(test_mirror_end_to_end SOURCES mirror_end_to_end_test.cpp LIBS nlohmann_json::nlohmann_json PER_BACKEND)
target_compile_definitions(test_mirror_end_to_end PRIVATE NLBT_EXE="$<TARGET_FILE:nlbt>"
                                                          MIRROR_TEAPOT_EXE="$<TARGET_FILE:mirror_teapot>"
                                                          MULTI_BOUNCE_EXE="$<TARGET_FILE:multi_bounce>"
                                                          REFRACTION_EXE="$<TARGET_FILE:refraction>")
add_dependencies(test_mirror_end_to_end nlbt mirror_teapot multi_bounce refraction)

# test_embed_gl: the embedding sample's engine draws its scene and shows nlbt's picture on its mirror; it checks
# itself (the mirror's pixels are nlbt's) and fails otherwise.
if(TARGET embed_gl)
  add_test(NAME test_embed_gl COMMAND embed_gl --frames 2 --width 160 --height 120
           --out ${PROJECT_BINARY_DIR}/test-artifacts)
  set_tests_properties(test_embed_gl PROPERTIES ENVIRONMENT "EGL_PLATFORM=surfaceless" LABELS gl)
endif()

# test_embed_vulkan: the Vulkan embedding sample records nlbt into its own command buffers, two frames in flight, with
# the validation layer; it checks itself (no CPU wait in nlbt, every frame's statistics, its markers against nlbt's
# depth, its last frame against render()'s picture) and fails otherwise.
if(TARGET embed_vulkan)
  add_test(NAME test_embed_vulkan COMMAND embed_vulkan --frames 3 --width 160 --height 120 --validation 1
           --compare-render 1 --out ${PROJECT_BINARY_DIR}/test-artifacts)
  set_tests_properties(test_embed_vulkan PROPERTIES LABELS vulkan)
endif()
