# The JSON Schemas and OpenAPI documents, compiled into the binaries (see cmake/SeampathEmbed.cmake).
file(GLOB_RECURSE SEAMPATH_PROTO_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.json)
set(embedded ${CMAKE_CURRENT_BINARY_DIR}/proto_json_embedded.cpp)
seampath_embed(${embedded} ${CMAKE_CURRENT_SOURCE_DIR} ${SEAMPATH_PROTO_FILES})
seampath_library(seampath_proto_json SOURCES ${embedded})
