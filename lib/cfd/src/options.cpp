#include "idem/cfd/options.hpp"

#include <cmath>
#include <optional>
#include <utility>

#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"

namespace idem::cfd {

using config::Range;
using config::Section;

namespace {
const std::vector<std::string>& type_names() {
  static const std::vector<std::string> kNames = {"wall", "slip", "periodic", "outlet"};
  return kNames;
}

// The first inconsistency of a set of options: (key under scene.fluid, reason).
std::optional<std::pair<std::string, std::string>> first_problem(const FluidOptions& o) {
  const Grid& g = o.grid;
  for (int a = 0; a < 3; ++a) {
    if (!(g.hi[a] > g.lo[a]))
      return std::make_pair(std::string("box"), cat("box.max must exceed box.min along ", "xyz"[a], " (",
                                                    g.lo[a], " to ", g.hi[a], " m)"));
    if (g.cells[a] < 1) return std::make_pair(std::string("cells"), cat("cells along ", "xyz"[a], " must be at least 1"));
  }
  if (static_cast<double>(g.cells[0]) * g.cells[1] * g.cells[2] > 2.0e9)
    return std::make_pair(std::string("cells"), cat("the grid has ", static_cast<double>(g.cells[0]) * g.cells[1] * g.cells[2],
                                                    " cells; at most 2e9 are supported"));
  for (int a = 0; a < 3; ++a) {
    const BoundaryCondition& lo = o.boundaries[face_index(a, 0)];
    const BoundaryCondition& hi = o.boundaries[face_index(a, 1)];
    const bool plo = lo.type == BoundaryType::kPeriodic, phi = hi.type == BoundaryType::kPeriodic;
    if (plo != phi) {
      const int p = plo ? face_index(a, 0) : face_index(a, 1), q = plo ? face_index(a, 1) : face_index(a, 0);
      return std::make_pair(std::string("boundaries"),
                            cat(face_name(p), " is periodic but ", face_name(q), " is ",
                                boundary_type_name(o.boundaries[q].type),
                                "; a periodic axis needs both of its faces periodic"));
    }
    for (int side = 0; side < 2; ++side) {
      const BoundaryCondition& b = o.boundaries[face_index(a, side)];
      bool moving = false;
      for (double v : b.velocity) {
        if (!std::isfinite(v))
          return std::make_pair(std::string("boundaries"), cat(face_name(face_index(a, side)), ": velocity is not finite"));
        moving = moving || v != 0.0;
      }
      if (moving && b.type != BoundaryType::kWall)
        return std::make_pair(std::string("boundaries"),
                              cat(face_name(face_index(a, side)), " is ", boundary_type_name(b.type),
                                  ": only a wall takes a velocity"));
    }
    const bool no_slip = lo.type == BoundaryType::kWall || hi.type == BoundaryType::kWall;
    if (no_slip && g.cells[a] < 2)
      return std::make_pair(std::string("cells"),
                            cat("a no-slip wall on ", "xyz"[a], "- or ", "xyz"[a], "+ needs at least 2 cells along ",
                                "xyz"[a], " (the wall closure is quadratic); make the faces slip or periodic for a "
                                "one-cell-thick axis"));
  }
  // A closed box (no outlet) cannot take a net volume flux through its walls.
  bool open = false;
  for (const auto& b : o.boundaries) open = open || b.type == BoundaryType::kOutlet;
  if (!open) {
    double net = 0, scale = 0;
    std::string parts;
    for (int a = 0; a < 3; ++a) {
      const double area = (g.hi[(a + 1) % 3] - g.lo[(a + 1) % 3]) * (g.hi[(a + 2) % 3] - g.lo[(a + 2) % 3]);
      for (int side = 0; side < 2; ++side) {
        const BoundaryCondition& b = o.boundaries[face_index(a, side)];
        if (b.type != BoundaryType::kWall || b.velocity[a] == 0.0) continue;
        const double inflow = (side == 0 ? 1.0 : -1.0) * b.velocity[a] * area;  // m³/s into the box
        net += inflow;
        scale += std::fabs(inflow);
        parts += cat(parts.empty() ? "" : ", ", face_name(face_index(a, side)), " ", inflow);
      }
    }
    if (scale > 0 && std::fabs(net) > 1e-12 * scale)
      return std::make_pair(std::string("boundaries"),
                            cat("the box is closed (no outlet) but the walls' normal velocities push a net ", net,
                                " m³/s into it (", parts, " m³/s); an incompressible fluid cannot take that: "
                                "balance them or make a face an outlet"));
  }
  if (!(o.density > 0) || !(o.kinematic_viscosity > 0))
    return std::make_pair(std::string("density"), std::string("density and kinematic_viscosity must be positive"));
  if (o.viscous_scheme != "auto" && o.viscous_scheme != "explicit" && o.viscous_scheme != "implicit")
    return std::make_pair(std::string("viscous_scheme"), cat("'", o.viscous_scheme, "' is not one of: auto, explicit, implicit"));
  if (o.pressure_solver != "fft" && o.pressure_solver != "fft3" && o.pressure_solver != "cg")
    return std::make_pair(std::string("pressure_solver"), cat("'", o.pressure_solver, "' is not one of: fft, fft3, cg"));
  return std::nullopt;
}
}  // namespace

BoundaryType parse_boundary_type(const std::string& name, const std::string& where) {
  if (name == "wall") return BoundaryType::kWall;
  if (name == "slip") return BoundaryType::kSlip;
  if (name == "periodic") return BoundaryType::kPeriodic;
  if (name == "outlet") return BoundaryType::kOutlet;
  throw ConfigError(cat(where, ": unknown boundary type '", name, "'; valid: ", join(type_names()),
                        did_you_mean(name, type_names())));
}

bool FluidOptions::read(Section& scene, bool grid_optional) {
  if (!scene.has("fluid")) {
    scene.skip("fluid");
    return false;
  }
  Section f = scene.section("fluid", "the incompressible fluid (its presence makes the run wet)");
  f.read("density", density, {"kg/m^3", Range::positive(), "fluid density"});
  f.read("kinematic_viscosity", kinematic_viscosity, {"m^2/s", Range::positive(), "kinematic viscosity ν"});
  has_box = !grid_optional || f.has("box");
  has_cells = !grid_optional || f.has("cells");
  if (has_box) {
    f.require("box");
    Section box = f.section("box", "the fluid domain, an axis-aligned box");
    box.require("min");
    box.require("max");
    box.read("min", grid.lo, {"m", Range::any(), "minimum corner"});
    box.read("max", grid.hi, {"m", Range::any(), "maximum corner"});
  } else {
    f.skip("box");
  }
  if (has_cells) {
    f.require("cells");
    f.read("cells", grid.cells, {"", Range::closed(1, 1 << 20), "cells along x, y, z"});
  } else {
    f.skip("cells");
  }

  Section b = f.section("boundaries", "per face: wall, slip, periodic, outlet, or {type: wall, velocity: [u, v, w]}");
  for (int face = 0; face < 6; ++face) {
    const std::string key = face_name(face);
    BoundaryCondition& bc = boundaries[face];
    std::string type = boundary_type_name(bc.type);
    if (b.is_map(key)) {
      Section fs = b.section(key);
      fs.require("type");
      fs.read_choice("type", type, type_names(), {"", Range::any(), "boundary type"});
      fs.read("velocity", bc.velocity, {"m/s", Range::any(), "wall velocity (walls only)"});
    } else {
      b.read_choice(key, type, type_names(), {"", Range::any(), "boundary type"});
    }
    bc.type = parse_boundary_type(type, b.child_path(key));
  }
  f.read("body_force", body_force, {"m/s^2", Range::any(), "extra uniform acceleration, e.g. a driving pressure gradient"});
  f.read("initial_velocity", initial_velocity, {"m/s", Range::any(), "uniform initial velocity (projected at t = 0)"});
  f.read("cfl", cfl, {"", Range::open_closed(0, 1.7), "Courant number of the automatic time step (RK3: stable to √3)"});
  f.read("diffusion_number", diffusion_number,
         {"", Range::open_closed(0, 0.6), "ν·Δt·Σ1/h² of the automatic time step (RK3: stable to 0.544 with walls, 0.628 without)"});
  f.read("courant_limit", courant_limit, {"", Range::positive(), "a step above this Courant number stops the run (exit 3)"});
  f.read_choice("viscous_scheme", viscous_scheme, {"auto", "explicit", "implicit"},
                {"", Range::any(), "diffusion in the RK3 stages (explicit, third order) or Crank-Nicolson "
                                   "(implicit, second order, no viscous step limit); auto: implicit where the "
                                   "viscous limit would set the step"});
  f.read("implicit_diffusion_number", implicit_diffusion_number,
         {"", Range::open_closed(0, 100), "ν·Δt·Σ1/h² cap of the automatic step with implicit diffusion (accuracy)"});
  f.read_choice("pressure_solver", pressure_solver, {"fft", "fft3", "cg"},
                {"", Range::any(), "fft: FFTW transforms along x, y and a direct tridiagonal solve along z; "
                                   "fft3: transforms along all three axes; cg: preconditioned conjugate gradients"});
  f.read("cg_tolerance", cg_tolerance, {"", Range::open_closed(0, 1e-3), "relative residual of the cg solver"});
  f.read_choice("fft_planner", fft_planner, {"estimate", "measure"},
                {"", Range::any(), "estimate: the same FFTW plan (and bits) every run; measure: timed plans"});
  f.read("steady_tolerance", steady_tolerance,
         {"m/s^2", Range::non_negative(), "stop once max|du/dt| is below this (0: run to end_time)"});
  if (has_box && has_cells)
    if (auto p = first_problem(*this)) f.fail(p->first, p->second);
  return true;
}

void FluidOptions::check() const {
  if (auto p = first_problem(*this)) throw ConfigError(cat("scene.fluid.", p->first, ": ", p->second));
}

}  // namespace idem::cfd
