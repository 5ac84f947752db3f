seampath_test(path_test LABEL unit SOURCES tool_frames_test.cpp DEPS seampath_path)
