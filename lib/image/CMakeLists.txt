idem_module(image
  SOURCES src/synthetic_ct.cpp src/tiff_stack.cpp src/edt.cpp
  DEPENDS idem::io Eigen3::Eigen opencv_core opencv_imgproc opencv_imgcodecs TBB::tbb)
