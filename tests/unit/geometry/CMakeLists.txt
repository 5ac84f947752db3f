seampath_test(geometry_test LABEL unit
  SOURCES
    types_test.cpp
    json_codec_test.cpp
    primitives_test.cpp
  DEPS seampath_geometry seampath_geometry_json)
