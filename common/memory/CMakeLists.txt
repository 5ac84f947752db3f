# seampath_memory: the process's allocator policy (header only): keep freed memory for the next
# request (services, benchmarks).
add_library(seampath_memory INTERFACE)
target_include_directories(seampath_memory INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
