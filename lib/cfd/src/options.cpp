#include "idem/cfd/options.hpp"

#include <cmath>
#include <optional>
#include <utility>

#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"

namespace idem::cfd {

using config::Range;
using config::Section;

const config::Choices<BoundaryType>& boundary_types() {
  // What each means is said once, in grid.hpp and in the comment of scene.fluid.boundaries.
  static const config::Choices<BoundaryType> table{
      {BoundaryType::kWall, "wall", ""},
      {BoundaryType::kSlip, "slip", ""},
      {BoundaryType::kPeriodic, "periodic", ""},
      {BoundaryType::kOutlet, "outlet", ""},
  };
  return table;
}

const config::Choices<std::string>& viscous_schemes() {
  static const config::Choices<std::string> table =
      config::names({{"auto", "implicit where the viscous limit would set the step"},
                     {"explicit", "in the RK3 stages, third order"},
                     {"implicit", "Crank-Nicolson, second order, no viscous step limit"}});
  return table;
}

const config::Choices<std::string>& pressure_solvers() {
  static const config::Choices<std::string> table =
      config::names({{"fft", "FFTW transforms along x, y and a direct tridiagonal solve along z"},
                     {"fft3", "transforms along all three axes"},
                     {"cg", "preconditioned conjugate gradients"}});
  return table;
}

const config::Choices<std::string>& fft_planners() {
  static const config::Choices<std::string> table = config::names(
      {{"estimate", "the same FFTW plan (and bits) every run"}, {"measure", "timed plans"}});
  return table;
}

namespace {

// The first inconsistency of a set of options: the key under scene.fluid and why (the ranges
// and names of single keys are the table's).
config::Problem first_problem(const FluidOptions& o) {
  const Grid& g = o.grid;
  for (int a = 0; a < 3; ++a) {
    if (!(g.hi[a] > g.lo[a]))
      return {"box", cat("box.max must exceed box.min along ", "xyz"[a], " (", g.lo[a], " to ", g.hi[a], " m)")};
    if (g.cells[a] < 1) return {"cells", cat("cells along ", "xyz"[a], " must be at least 1")};
  }
  if (static_cast<double>(g.cells[0]) * g.cells[1] * g.cells[2] > 2.0e9)
    return {"cells", cat("the grid has ", static_cast<double>(g.cells[0]) * g.cells[1] * g.cells[2],
                         " cells; at most 2e9 are supported")};
  for (int a = 0; a < 3; ++a) {
    const BoundaryCondition& lo = o.boundaries[face_index(a, 0)];
    const BoundaryCondition& hi = o.boundaries[face_index(a, 1)];
    const bool plo = lo.type == BoundaryType::kPeriodic, phi = hi.type == BoundaryType::kPeriodic;
    if (plo != phi) {
      const int p = plo ? face_index(a, 0) : face_index(a, 1), q = plo ? face_index(a, 1) : face_index(a, 0);
      return {"boundaries", cat(face_name(p), " is periodic but ", face_name(q), " is ",
                                boundary_type_name(o.boundaries[q].type),
                                "; a periodic axis needs both of its faces periodic")};
    }
    for (int side = 0; side < 2; ++side) {
      const BoundaryCondition& b = o.boundaries[face_index(a, side)];
      bool moving = false;
      for (double v : b.velocity) {
        if (!std::isfinite(v)) return {"boundaries", cat(face_name(face_index(a, side)), ": velocity is not finite")};
        moving = moving || v != 0.0;
      }
      if (moving && b.type != BoundaryType::kWall)
        return {"boundaries", cat(face_name(face_index(a, side)), " is ", boundary_type_name(b.type),
                                  ": only a wall takes a velocity")};
    }
    const bool no_slip = lo.type == BoundaryType::kWall || hi.type == BoundaryType::kWall;
    if (no_slip && g.cells[a] < 2)
      return {"cells", cat("a no-slip wall on ", "xyz"[a], "- or ", "xyz"[a], "+ needs at least 2 cells along ",
                           "xyz"[a], " (the wall closure is quadratic); make the faces slip or periodic for a "
                           "one-cell-thick axis")};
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
      return {"boundaries", cat("the box is closed (no outlet) but the walls' normal velocities push a net ", net,
                                " m³/s into it (", parts, " m³/s); an incompressible fluid cannot take that: "
                                "balance them or make a face an outlet")};
  }
  return {};
}

// One face of scene.fluid.boundaries: a type name, or a map {type, velocity}.
config::Option<FluidOptions> boundary(int face) {
  auto type_of = [face](auto& o) -> auto& { return o.boundaries[face].type; };
  const config::Spec spec{"", Range::any(), "boundary type"};
  const auto as_name = config::choice_at<FluidOptions>(face_name(face), type_of, boundary_types(), spec);
  const auto as_map = config::choice_at<FluidOptions>("type", type_of, boundary_types(), spec).required();
  return config::Option<FluidOptions>(
      face_name(face), spec,
      [face, as_name, as_map](Section& b, const std::string& key, FluidOptions& o) {
        if (!b.is_map(key)) return as_name.read(b, o);
        Section fs = b.section(key);
        as_map.read(fs, o);
        fs.read("velocity", o.boundaries[face].velocity, {"m/s", Range::any(), "wall velocity (walls only)"});
      },
      [as_name](const FluidOptions& o, const std::string& path) { as_name.check(o, path); });
}

}  // namespace

BoundaryType parse_boundary_type(const std::string& name, const std::string& where) {
  return boundary_types().parse(name, where);
}

const config::OptionTable<FluidOptions>& FluidOptions::options() {
  using O = FluidOptions;
  static const config::OptionTable<O> box{{
      config::Option<O>{"min", &O::grid, &Grid::lo, {"m", Range::any(), "minimum corner"}}.required(),
      config::Option<O>{"max", &O::grid, &Grid::hi, {"m", Range::any(), "maximum corner"}}.required(),
  }};
  static const config::OptionTable<O> boundaries{
      {boundary(0), boundary(1), boundary(2), boundary(3), boundary(4), boundary(5)}};
  static const config::OptionTable<O> table{
      {
          {"density", &O::density, {"kg/m^3", Range::positive(), "fluid density"}},
          {"kinematic_viscosity", &O::kinematic_viscosity, {"m^2/s", Range::positive(), "kinematic viscosity ν"}},
          config::section("box", box, "the fluid domain, an axis-aligned box").when([](const O& o) { return o.has_box; }).required(),
          config::Option<O>{"cells", &O::grid, &Grid::cells, {"", Range::closed(1, 1 << 20), "cells along x, y, z"}}
              .when([](const O& o) { return o.has_cells; })
              .required(),
          config::section("boundaries", boundaries,
                          "per face: wall, slip, periodic, outlet, or {type: wall, velocity: [u, v, w]}"),
          {"body_force", &O::body_force,
           {"m/s^2", Range::any(), "extra uniform acceleration, e.g. a driving pressure gradient"}},
          {"initial_velocity", &O::initial_velocity,
           {"m/s", Range::any(), "uniform initial velocity (projected at t = 0)"}},
          {"cfl", &O::cfl, {"", Range::open_closed(0, 1.7), "Courant number of the automatic time step (RK3: stable to √3)"}},
          {"diffusion_number", &O::diffusion_number,
           {"", Range::open_closed(0, 0.6),
            "ν·Δt·Σ1/h² of the automatic time step (RK3: stable to 0.544 with walls, 0.628 without)"}},
          {"courant_limit", &O::courant_limit,
           {"", Range::positive(), "a step above this Courant number stops the run (exit 3)"}},
          config::choice("viscous_scheme", &O::viscous_scheme, viscous_schemes(),
                         {"", Range::any(), "how the viscous term is integrated"}),
          {"implicit_diffusion_number", &O::implicit_diffusion_number,
           {"", Range::open_closed(0, 100), "ν·Δt·Σ1/h² cap of the automatic step with implicit diffusion (accuracy)"}},
          config::choice("pressure_solver", &O::pressure_solver, pressure_solvers(),
                         {"", Range::any(), "the pressure Poisson solver"}),
          {"cg_tolerance", &O::cg_tolerance, {"", Range::open_closed(0, 1e-3), "relative residual of the cg solver"}},
          config::choice("fft_planner", &O::fft_planner, fft_planners(), {"", Range::any(), "how FFTW plans are made"}),
          {"steady_tolerance", &O::steady_tolerance,
           {"m/s^2", Range::non_negative(), "stop once max|du/dt| is below this (0: run to end_time)"}},
      },
      {config::Rule<O>(first_problem)}};
  return table;
}

bool FluidOptions::read(Section& scene, bool grid_optional) {
  if (!scene.has("fluid")) {
    scene.skip("fluid");
    return false;
  }
  Section f = scene.section("fluid", "the incompressible fluid (its presence makes the run wet)");
  has_box = !grid_optional || f.has("box");
  has_cells = !grid_optional || f.has("cells");
  options().read_keys(f, *this);
  // The consistency of box, cells and boundaries once the grid is complete (else check() later).
  if (has_box && has_cells) options().apply_rules(f, *this);
  return true;
}

void FluidOptions::check() const { options().check(*this, "scene.fluid"); }

}  // namespace idem::cfd
