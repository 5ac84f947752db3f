file(GLOB SEAMPATH_EXPORT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
seampath_test(export_core_test LABEL unit SOURCES ${SEAMPATH_EXPORT_TESTS} DEPS seampath_export_core)
