idem_module(assembly
  SOURCES src/morph.cpp src/column.cpp
  DEPENDS idem::levelset idem::io TBB::tbb)
