# Beam tree (engine/beam_tree): level-1 and level-2 construction, Eq. 5 blending, per-beam culling, errors,
# and the mirror-teapot timings. CPU only; the beam oracle of tests/beam checks bounds on the tree's beams.
nlbt_add_test(test_beam_tree
  SOURCES tree_fixtures.cpp beam_tree_test.cpp beam_cull_test.cpp beam_levels_test.cpp beam_teapot_test.cpp beam_lod_test.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/../beam/beam_oracle.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../beam/beam_cases.cpp
  LIBS nlbt_core nlbt_scenes)
target_include_directories(test_beam_tree PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../beam)
