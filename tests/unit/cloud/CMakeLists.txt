seampath_test(cloud_test LABEL unit SOURCES cloud_io_test.cpp ply_writer_test.cpp DEPS seampath_cloud)
