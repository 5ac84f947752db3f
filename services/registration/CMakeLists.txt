add_subdirectory(core)
add_executable(seampath-registration main.cpp)
target_link_libraries(seampath-registration PRIVATE seampath_service seampath_warnings)
