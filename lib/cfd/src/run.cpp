// The fluid-alone run of simulate (run.hpp).
#include "idem/cfd/run.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "idem/cfd/output.hpp"
#include "idem/cfd/solver.hpp"
#include "idem/core/error.hpp"
#include "idem/core/log.hpp"
#include "idem/core/progress.hpp"
#include "idem/core/strings.hpp"
#include "idem/core/timer.hpp"
#include "idem/io/tool.hpp"

namespace idem::cfd {

FluidRunSummary run_fluid(const FluidOptions& fluid, const RunTime& simulate, const std::string& output,
                          const h5::FileInfo& info, FluidDistribution distribution) {
  FluidSolver solver(fluid, distribution);
  const Grid& g = solver.grid();
  const double end = simulate.end_time, interval = simulate.output_interval;
  solver.set_track_change(fluid.steady_tolerance > 0);
  {
    const double dt0 = simulate.time_step ? *simulate.time_step : solver.stable_time_step();
    std::string faces;
    for (int f = 0; f < 6; ++f) faces += cat(f ? " " : "", face_name(f), ":", boundary_type_name(fluid.boundaries[f].type));
    log::info("fluid: ", g.cells[0], " x ", g.cells[1], " x ", g.cells[2], " cells of ", g.spacing(0), " x ",
              g.spacing(1), " x ", g.spacing(2), " m; ", faces, "; ν = ", fluid.kinematic_viscosity, " m²/s; Δt ",
              simulate.time_step ? "fixed " : "auto, now ", dt0, " s (Courant ", solver.courant_number(dt0),
              ", diffusion number ", solver.diffusion_number(dt0), "); to t = ", end, " s, a frame every ", interval,
              " s");
  }
  if (simulate.time_step) {
    const double limit = solver.stable_time_step();
    if (*simulate.time_step > limit * (1.0 + 1e-12))
      log::warn("fluid: the fixed time step ", *simulate.time_step, " s is above the step that cfl ", fluid.cfl,
                " and diffusion_number ", fluid.diffusion_number, " allow now (", limit, " s); it may be unstable");
  }

  // Distributed, rank 0 writes; the others take part in each frame's gathers.
  std::optional<FluidRunWriter> writer;
  if (solver.rank() == 0) writer.emplace(output, info, g, fluid.boundaries);
  auto write_frame = [&] {
    if (writer) writer->write_frame(solver);
    else FluidRunWriter::take_part(solver);
  };
  int frames = 1;
  write_frame();
  if (solver.distributed())
    log::info("fluid: decomposed over ", solver.ranks(), " MPI ranks in z-slabs (rank 0: cell planes ",
              solver.plane_begin(), " to ", solver.plane_end() - 1, ")");
  FluidRunSummary summary;
  Progress progress("fluid, simulated time", 1000, "‰");
  Timer timer;
  long frame = 1;  // index of the next frame
  // Times are compared with a relative slack, so that round-off never makes a sliver step.
  const double slack = 1e-9 * interval;
  while (solver.time() < end - slack) {
    const double t = solver.time();
    double dt = simulate.time_step ? *simulate.time_step : solver.stable_time_step();
    if (!simulate.time_step && dt < 1e-12 * end)
      throw NumericalError(cat("fluid: the automatic time step collapsed to ", dt, " s at step ", solver.step_count(),
                               " (t = ", t, " s, max|u| = ", solver.max_velocity(), " m/s): the flow is blowing up"));
    const double next_frame = std::min(end, frame * interval);
    bool at_frame = false;
    if (t + dt >= next_frame - slack) {
      dt = next_frame - t;
      at_frame = next_frame == frame * interval || std::fabs(next_frame - frame * interval) <= slack;
    }
    const StepInfo s = solver.step(dt);
    summary.change_rate = s.change_rate;
    if (at_frame) {
      write_frame();
      ++frames;
      ++frame;
    }
    if (fluid.steady_tolerance > 0 && s.change_rate >= 0 && s.change_rate < fluid.steady_tolerance &&
        solver.step_count() > 10) {
      summary.steady = true;
      if (!at_frame) {
        write_frame();
        ++frames;
      }
      log::info("fluid: steady at t = ", solver.time(), " s (max|∂u/∂t| = ", s.change_rate, " m/s² < ",
                fluid.steady_tolerance, ")");
      break;
    }
    progress.set(static_cast<std::int64_t>(1000.0 * solver.time() / end));
  }
  progress.finish();
  summary.wall_seconds = timer.seconds();
  summary.steps = solver.step_count();
  summary.end_time = solver.time();
  summary.max_divergence = solver.max_divergence();
  summary.cell_updates_per_second =
      summary.wall_seconds > 0 ? static_cast<double>(g.cell_count()) * summary.steps / summary.wall_seconds : 0.0;
  summary.frames = frames;
  if (writer) writer->commit();
  double umax = solver.max_velocity();
  if (solver.distributed()) {
    const FluidTimes& t = solver.times();
    log::info("fluid, rank 0 of ", solver.ranks(), ": steps ", t.step, " s, of which Poisson solves ", t.poisson,
              " s, halo exchanges ", t.halo, " s, z line solves ", t.z_lines, " s, reductions ", t.reduce, " s");
  } else {
    const FluidTimes& t = solver.times();
    log::info("fluid: steps ", t.step, " s, of which Poisson solves ", t.poisson, " s, z line solves ", t.z_lines, " s");
  }
  const double h = std::min({g.spacing(0), g.spacing(1), g.spacing(2)});
  log::info("fluid: ", summary.steps, " steps to t = ", summary.end_time, " s in ", format_duration(summary.wall_seconds),
            " (", format_count(summary.cell_updates_per_second), " cell-updates/s); max|∇·u| = ",
            summary.max_divergence, " 1/s (", umax > 0 ? summary.max_divergence * h / umax : 0.0, " of max|u|/h); ",
            summary.frames, " frames in ", output, " and ", FluidRunWriter::xdmf_path(output));
  return summary;
}


}  // namespace idem::cfd
