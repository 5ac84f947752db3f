# One test target per concern, so that each can be built and run on its own.
file(GLOB SEAMPATH_REG_SYNTH_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_synthetic_test.cpp)
file(GLOB SEAMPATH_REG_DATA_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_data_test.cpp)
seampath_test(registration_core_test LABEL unit
  SOURCES ${SEAMPATH_REG_SYNTH_TESTS} synthetic_parts.cpp
  DEPS seampath_registration_core seampath_cad_core seampath_mesh)
seampath_test(registration_data_test LABEL unit TIMEOUT 300
  SOURCES ${SEAMPATH_REG_DATA_TESTS} synthetic_parts.cpp
  DEPS seampath_registration_core seampath_cad_core seampath_mesh seampath_cloud)
# The surfel tests (surfel_*_synthetic_test.cpp) test the private surfel reduction (src/surfels.hpp) directly.
target_include_directories(registration_core_test PRIVATE ${PROJECT_SOURCE_DIR}/services/registration/core/src)
