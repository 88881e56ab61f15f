idem_module(levelset
  SOURCES src/grid.cpp
  DEPENDS idem::image Eigen3::Eigen)
