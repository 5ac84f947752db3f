# seampath_registration_core: steps 4–5 of the method (paper §5–6): ICP of the visible CAD sample
# to the scan, global RMSE, control points moved along u onto the scan, local RMSE, verdict.
# Pure geometry; Embree, nanoflann and PCL (coarse alignment only) stay inside src/.
file(GLOB SEAMPATH_REGISTRATION_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
seampath_library(seampath_registration_core
  SOURCES ${SEAMPATH_REGISTRATION_CORE_SOURCES}
  PUBLIC_DEPS seampath_geometry seampath_path seampath_cloud tl::expected Eigen3::Eigen
  PRIVATE_DEPS seampath_nanoflann seampath_raycast seampath_parallel
    pcl_common pcl_features pcl_search pcl_kdtree pcl_registration)
