# seampath_parallel: header-only splitting of [0, n) over std::threads (cad ray batches,
# registration correspondences and sums).
add_library(seampath_parallel INTERFACE)
target_include_directories(seampath_parallel INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(seampath_parallel INTERFACE Threads::Threads)
