# One test target per core part, so that each can be built and run on its own.
file(GLOB SEAMPATH_CAD_PICKING_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/picking*_test.cpp)
file(GLOB SEAMPATH_CAD_VISIBLE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/visible_surface*_test.cpp)
foreach(part PICKING VISIBLE)
  if(SEAMPATH_CAD_${part}_TESTS)
    string(TOLOWER ${part} lower)
    seampath_test(cad_${lower}_test LABEL unit SOURCES ${SEAMPATH_CAD_${part}_TESTS} DEPS seampath_cad_core)
  endif()
endforeach()
