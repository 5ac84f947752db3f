# bench_scan_decode: stripe decoding of a simulated 1280×1024 8-bit image (issue 4).
add_executable(bench_scan_decode bench_scan_decode.cpp)
target_link_libraries(bench_scan_decode PRIVATE seampath_scan_core seampath_warnings)
