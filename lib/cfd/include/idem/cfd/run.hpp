// The fluid alone, from t = 0 to simulate.end_time, frames every simulate.output_interval
// (output.hpp): what `simulate SCENE.yaml` runs for a scene with a fluid and no grains
// (lib/simulate dispatches).
#pragma once

#include <string>
#include <vector>

#include "idem/cfd/options.hpp"
#include "idem/core/run_time.hpp"
#include "idem/cfd/solver.hpp"
#include "idem/io/h5.hpp"

namespace idem::io {
class Context;
}

namespace idem::cfd {

struct FluidRunSummary {
  long steps = 0;
  double end_time = 0;           // s, simulated
  int frames = 0;
  double wall_seconds = 0;       // s, the time loop alone (output included)
  double max_divergence = 0;     // 1/s, at the end
  double change_rate = -1;       // m/s², max|∂u/∂t| of the last step (when tracked)
  bool steady = false;           // stopped by steady_tolerance
  double cell_updates_per_second = 0;  // cells × steps / wall time
};

// Runs the fluid and writes `output` (+ .xdmf). `info` gives the root attributes. kSlabs: over
// the MPI ranks in z-slabs (solver.hpp), collective; rank 0 writes the file, bit for bit the
// serial run's.
FluidRunSummary run_fluid(const FluidOptions& fluid, const RunTime& simulate, const std::string& output,
                          const h5::FileInfo& info, FluidDistribution distribution = FluidDistribution::kSerial);

}  // namespace idem::cfd
