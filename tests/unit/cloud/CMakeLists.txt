seampath_test(cloud_test LABEL unit SOURCES cloud_io_test.cpp ply_writer_test.cpp DEPS seampath_cloud)
# PCL writes the reference files of the binary_compressed test; the library itself links no PCL.
seampath_test(cloud_pcd_compressed_test LABEL unit SOURCES pcd_compressed_test.cpp DEPS seampath_cloud pcl_common pcl_io)
