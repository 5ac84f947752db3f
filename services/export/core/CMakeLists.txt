# seampath_export_core: step 6 of the method (paper §6): a verified path and program settings in,
# the text of RobotStudio XML, ABB RAPID, KUKA KRL, FANUC LS, JSON and CSV files out.
# Pure text generation; no HTTP, no JSON transport, no artifacts.
file(GLOB SEAMPATH_EXPORT_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
seampath_library(seampath_export_core
  SOURCES ${SEAMPATH_EXPORT_CORE_SOURCES}
  PUBLIC_DEPS seampath_geometry tl::expected Eigen3::Eigen)
