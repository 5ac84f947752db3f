file(GLOB SEAMPATH_SCAN_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# OpenCV: image_io_test writes its PNG/TIFF inputs with cv::imencode.
seampath_test(scan_core_test LABEL unit SOURCES ${SEAMPATH_SCAN_TESTS} DEPS seampath_scan_core seampath_mesh opencv_core opencv_imgcodecs)
