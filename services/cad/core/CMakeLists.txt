# seampath_cad_core: steps 1–2 of the method and the visibility constraint (paper §3, §5).
# Pure geometry: bytes/meshes/rays in, meshes/hits/frames/samples out. No HTTP, no JSON.
file(GLOB SEAMPATH_CAD_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
seampath_library(seampath_cad_core
  SOURCES ${SEAMPATH_CAD_CORE_SOURCES}
  PUBLIC_DEPS seampath_geometry seampath_raycast seampath_path seampath_cloud tl::expected Eigen3::Eigen
  PRIVATE_DEPS seampath_parallel)
