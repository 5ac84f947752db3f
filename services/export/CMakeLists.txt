add_subdirectory(core)
add_executable(seampath-export main.cpp)
target_link_libraries(seampath-export PRIVATE seampath_service seampath_warnings)
