# seampath_cloud: point clouds from and to bytes (PLY, PCD, XYZ readers; the binary PLY writer),
# PCA normals and voxel averaging. Shared by scan and registration; no PCL type in its headers.
file(GLOB SEAMPATH_CLOUD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
seampath_library(seampath_cloud
  SOURCES ${SEAMPATH_CLOUD_SOURCES}
  PUBLIC_DEPS seampath_geometry tl::expected Eigen3::Eigen
  PRIVATE_DEPS seampath_nanoflann pcl_common pcl_io)  # pcl_io: LZF of binary_compressed PCD only
