# Shared code (DESIGN.md §6): one library per component.
add_subdirectory(geometry)   # seampath_geometry: Eigen types and their JSON codec
add_subdirectory(json)       # seampath_json: JSON Schema validation (valijson), problem details
add_subdirectory(http)       # seampath_http: Beast server, router, client, metrics
add_subdirectory(artifacts)  # seampath_artifacts: sha256, blob store, artifact client, LRU cache
add_subdirectory(service)    # seampath_service: options, shared endpoints, service main loop
add_subdirectory(imaging)    # seampath_imaging: PNG encoding of images and depth maps (OpenCV)
add_subdirectory(parallel)   # seampath_parallel: [0, n) split over std::threads (header only)
add_subdirectory(memory)     # seampath_memory: keep freed memory for the next request (header only)
