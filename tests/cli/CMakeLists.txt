# The nlbt tool run as a user would: exit codes, messages, outputs.
nlbt_add_test(test_cli SOURCES cli_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli PRIVATE NLBT_EXE="$<TARGET_FILE:nlbt>")
add_dependencies(test_cli nlbt)
