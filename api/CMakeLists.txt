# nlbt_api (exported as nlbt::nlbt, archive libnlbt.a): the public API of include/nlbt over the engine core and every
# backend that was built. The one target an application links.
add_library(nlbt_api STATIC renderer.cpp)
set_target_properties(nlbt_api PROPERTIES EXPORT_NAME nlbt OUTPUT_NAME nlbt)
target_link_libraries(nlbt_api PUBLIC nlbt_core nlbt_backends PRIVATE nlbt_warnings $<BUILD_INTERFACE:nlbt_shader_headers>)
add_library(nlbt::nlbt ALIAS nlbt_api)
