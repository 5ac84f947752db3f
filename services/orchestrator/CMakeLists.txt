add_subdirectory(core)
add_executable(seampath-orchestrator main.cpp)
target_link_libraries(seampath-orchestrator PRIVATE seampath_service seampath_warnings)
