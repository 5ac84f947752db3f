# seampath_raycast: Embree ray casting and closest points on a triangle mesh (RayScene).
# Embree stays private: the public header holds only Eigen types.
file(GLOB SEAMPATH_RAYCAST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
seampath_library(seampath_raycast
  SOURCES ${SEAMPATH_RAYCAST_SOURCES}
  PUBLIC_DEPS seampath_geometry seampath_parallel Eigen3::Eigen
  PRIVATE_DEPS embree)
