idem_module(image
  SOURCES src/synthetic_ct.cpp src/tiff_stack.cpp src/edt.cpp
          src/stack_io.cpp src/threshold.cpp src/denoise.cpp src/watershed.cpp src/regions.cpp src/segment.cpp
  DEPENDS idem::io Eigen3::Eigen opencv_core opencv_imgproc opencv_imgcodecs opencv_photo TBB::tbb)
