# Every dependency comes from a Debian 12 package (scripts/debian-packages.txt).
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(yaml-cpp REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs photo)
find_package(TBB REQUIRED)
find_package(MPI REQUIRED COMPONENTS C)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
# Plots (analyze): PLplot's C API; PNGs come from its cairo driver (plplot-driver-cairo, a plug-in
# loaded at run time, so only the package list can require it).
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)

# Debian ships OpenVDB's find-module under its own cmake folder.
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB /usr/lib/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)

# HDF5 as an imported target (FindHDF5 gives variables only in CMake 3.18).
if(NOT TARGET idem::hdf5)
  add_library(idem::hdf5 INTERFACE IMPORTED)
  set_target_properties(idem::hdf5 PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${HDF5_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${HDF5_C_LIBRARIES}"
    INTERFACE_COMPILE_DEFINITIONS "${HDF5_DEFINITIONS}")
endif()
