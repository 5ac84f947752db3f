add_subdirectory(core)
add_executable(seampath-scan main.cpp)
target_link_libraries(seampath-scan PRIVATE seampath_service seampath_warnings)
