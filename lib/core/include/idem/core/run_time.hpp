// The time span of a simulation and its output grid, as the simulate layer reads them from the
// `simulate` section (end_time, time_step, output_interval) for the DEM, the fluid and the
// coupled run alike.
#pragma once

#include <optional>

namespace idem {

struct RunTime {
  double end_time = 0.45;            // s, simulated
  std::optional<double> time_step;   // s; nullopt ("auto"): from the stability limits
  double output_interval = 1.0e-3;   // s between frames
};

}  // namespace idem
