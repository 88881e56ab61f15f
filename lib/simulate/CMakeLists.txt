# The simulate tool's layer, above dem, cfd and coupling: the `simulate` section, the run kinds
# (dry, fluid, wet) and the settings each reads or refuses, the assembly's material overrides,
# the output-size guard, and the dispatch to dem::Runner, cfd::run_fluid and coupling::CoupledRun.
idem_module(simulate
  SOURCES src/simulate.cpp
  DEPENDS idem::coupling idem::dem idem::cfd idem::io idem::core)
