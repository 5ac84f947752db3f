# Tools for the demo and the tests (not services).
add_subdirectory(workpiece)
