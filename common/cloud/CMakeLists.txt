# seampath_cloud: point clouds from and to bytes (PLY, PCD, XYZ readers; the binary PLY writer),
# PCA normals and voxel averaging. Shared by scan and registration. No PCL: the one thing it took
# from PCL, LZF decompression, comes from liblzf, so the services that read clouds do not load
# PCL's I/O library and the VTK behind it.
file(GLOB SEAMPATH_CLOUD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
seampath_library(seampath_cloud
  SOURCES ${SEAMPATH_CLOUD_SOURCES}
  PUBLIC_DEPS seampath_geometry tl::expected Eigen3::Eigen
  PRIVATE_DEPS seampath_nanoflann seampath_lzf)
