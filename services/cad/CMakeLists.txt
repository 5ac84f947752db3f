add_subdirectory(core)
add_executable(seampath-cad main.cpp)
add_subdirectory(api)
target_link_libraries(seampath-cad PRIVATE seampath_cad_api seampath_service seampath_warnings)
