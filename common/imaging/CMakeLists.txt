seampath_library(seampath_imaging
  SOURCES src/png.cpp
  PRIVATE_DEPS opencv_core opencv_imgcodecs)
