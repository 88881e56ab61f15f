idem_module(levelset
  SOURCES src/grid.cpp src/field.cpp src/smoothing.cpp src/mass_properties.cpp src/surface.cpp
          src/nodes.cpp src/morphology.cpp src/grain_shape.cpp src/grain_io.cpp src/edt_build.cpp
          src/redistance.cpp src/size_distribution.cpp
  DEPENDS idem::image Eigen3::Eigen TBB::tbb opencv_core opencv_imgproc
  PRIVATE_DEPENDS OpenVDB::openvdb)
