add_subdirectory(core)
add_subdirectory(api)
add_executable(seampath-export main.cpp)
target_link_libraries(seampath-export PRIVATE seampath_export_api seampath_service seampath_warnings)
