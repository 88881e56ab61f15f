idem_module(dem
  SOURCES src/shape.cpp src/contact.cpp src/engine.cpp src/timestep.cpp src/run.cpp src/scene.cpp
  DEPENDS idem::levelset idem::io TBB::tbb)
