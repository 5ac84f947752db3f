# seampath_scan_core: step 3 of the method (paper §4): the scanner model (eq. 7), the simulator,
# stripe decoding, cloud ingestion and merge. Pure geometry and images; no HTTP, no JSON.
# OpenCV and PCL stay inside src/.
file(GLOB SEAMPATH_SCAN_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
seampath_library(seampath_scan_core
  SOURCES ${SEAMPATH_SCAN_CORE_SOURCES}
  PUBLIC_DEPS seampath_geometry seampath_cloud tl::expected Eigen3::Eigen
  PRIVATE_DEPS opencv_core opencv_imgproc opencv_imgcodecs Threads::Threads seampath_raycast
    pcl_common pcl_kdtree pcl_search pcl_registration)
