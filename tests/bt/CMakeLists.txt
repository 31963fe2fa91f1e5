# BT-mesh groundwork tests: the teapot, the BT mesh and its fine-surface mapping, the atlas layout,
# the dynamic sample scene and the glTF writer. CPU only.
nlbt_add_test(test_bt
  SOURCES mesh_checks.cpp teapot_test.cpp bt_mesh_test.cpp atlas_test.cpp dynamic_scene_test.cpp gltf_writer_test.cpp bt_resolution_test.cpp bump_test.cpp
  LIBS nlbt_core nlbt_scenes TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)
