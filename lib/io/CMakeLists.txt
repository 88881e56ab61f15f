idem_module(io
  SOURCES src/config.cpp src/atomic_output.cpp src/h5.cpp src/tool.cpp src/labels_file.cpp
          src/vdb.cpp src/grains_file.cpp src/h5md.cpp src/assembly_file.cpp src/plot.cpp src/contracts.cpp
  DEPENDS idem::core idem::hdf5 yaml-cpp
  PRIVATE_DEPENDS OpenVDB::openvdb PkgConfig::PLPLOT)
