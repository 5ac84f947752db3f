add_subdirectory(core)
add_subdirectory(api)
add_executable(seampath-scan main.cpp)
target_link_libraries(seampath-scan PRIVATE seampath_scan_api seampath_service seampath_warnings)
