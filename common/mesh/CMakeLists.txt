# seampath_mesh: triangle meshes from bytes (assimp: STL, OBJ, PLY, glTF/GLB, OFF, 3MF), welded,
# cleaned and scaled to mm. Shared by cad (CAD models) and scan/registration (scanned meshes).
file(GLOB SEAMPATH_MESH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
seampath_library(seampath_mesh
  SOURCES ${SEAMPATH_MESH_SOURCES}
  PUBLIC_DEPS seampath_geometry tl::expected
  PRIVATE_DEPS assimp::assimp)
