add_subdirectory(core)
add_executable(seampath-cad main.cpp)
target_link_libraries(seampath-cad PRIVATE seampath_cad_core seampath_service seampath_warnings)
