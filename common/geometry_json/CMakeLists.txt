# seampath_geometry_json: the JSON forms of the geometry types (DESIGN.md §2), apart from the
# types, so that the cores that use the types need no JSON library.
seampath_library(seampath_geometry_json
  SOURCES src/json_codec.cpp
  PUBLIC_DEPS seampath_geometry seampath_json nlohmann_json::nlohmann_json tl::expected)
