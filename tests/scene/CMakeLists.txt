nlbt_add_test(test_scene SOURCES gltf_loader_test.cpp gltf_bad_input_test.cpp scene_graph_test.cpp LIBS nlbt_core)
