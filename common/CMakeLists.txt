# The shared layer. Domain libraries (geometry and what several services do with it) first, then
# the service plumbing. No service library is linked from here: common → cores → APIs → binaries.
add_subdirectory(geometry)       # seampath_geometry: Eigen value types, primitives, units
add_subdirectory(json)           # seampath_json: JSON Schema validation (valijson), problem details
add_subdirectory(geometry_json)  # seampath_geometry_json: the JSON codecs of the geometry types
add_subdirectory(parallel)       # seampath_parallel: [0, n) split over std::threads (header only)
add_subdirectory(memory)         # seampath_memory: keep freed memory for the next request (header only)
add_subdirectory(raycast)        # seampath_raycast: Embree ray scene (intersect, occluded, closest point)
add_subdirectory(mesh)           # seampath_mesh: mesh loading and cleaning (assimp)
add_subdirectory(cloud)          # seampath_cloud: cloud reading and writing, normals, voxel averaging
add_subdirectory(path)           # seampath_path: tool frames and the paper's angles (build_path)
add_subdirectory(imaging)        # seampath_imaging: PNG encoding of images and depth maps (OpenCV)
add_subdirectory(http)           # seampath_http: Beast server, router, client, metrics
add_subdirectory(artifacts)      # seampath_artifacts: sha256, blob store, artifact client, LRU cache
add_subdirectory(service)        # seampath_service: options, shared endpoints, service main loop
