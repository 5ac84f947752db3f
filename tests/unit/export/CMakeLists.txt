# libxml2 validates the XML output against proto-json/export-program.xsd (tests only).
find_package(LibXml2 REQUIRED)
file(GLOB SEAMPATH_EXPORT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
seampath_test(export_core_test LABEL unit SOURCES ${SEAMPATH_EXPORT_TESTS}
  DEPS seampath_export_core nlohmann_json::nlohmann_json LibXml2::LibXml2)
