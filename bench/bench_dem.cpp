// bench_dem: throughput of the DEM on the 288-grain collapse column, and the input of the peers
// that run the same work (bench/README.md; issue 4, Benchmark). Not a test:
// bench/dem_bench.sh drives it beside YADE (level-set DEM) and LIGGGHTS (spheres).
//
//   bench_dem info ASSEMBLY
//       key=value lines: grains, shapes, nodes per grain, mean diameter, the automatic time
//       step, the walls (for the peers' scripts).
//   bench_dem prepare ASSEMBLY OUT.h5 --time T [--threads N]
//       runs the collapse from the assembly's state to T s (simulate's defaults) and writes that
//       state as an assembly (schema idem/assembly, with its .vdb), so that a throughput run
//       starts in the contact-rich phase instead of the free fall of the lattice. The gate is
//       released at t = 0 and stays released. Shear histories are not carried (nor can the
//       peers take them), so every solver starts from the same positions and velocities alone.
//   bench_dem throughput ASSEMBLY --steps N [--threads "1 2"] [--repeat R] [--label M01]
//                        [--analytic-spheres] [--time-step DT] [--node-skin F]
//       N steps of simulate's run loop (dem::Runner: contacts, integration, self-checks; no
//       frames written) from the assembly's state, for each thread count, R times each. One
//       CSV row per run:
//         solver,case,grains,nodes_per_grain,threads,steps,time_step_s,wall_s,grain_steps_per_s,
//         node_checks_per_step,node_checks_per_s,contact_pairs_mean,contact_nodes_mean,repeat
//       wall_s is Runner::run's loop alone (loading the assembly excluded). solver is `idem`, or
//       `idem_analytic` with --analytic-spheres (exact sphere-sphere and sphere-wall contact,
//       DemSettings::analytic_spheres). --node-skin sets Engine::node_skin (the forces do not
//       change). node checks: nodes interpolated in a partner's level set (and wall nodes below
//       the plane), RunSummary::node_checks.
//   bench_dem export-yade ASSEMBLY DIR
//       the state for bench/yade_column.py: DIR/meta.txt (key value), DIR/shapes.txt (one line per
//       shape: index nx ny nz ox oy oz h nodes volume), DIR/shape_<k>.f64 (φ, float64, x
//       slowest and z fastest as YADE's distField[i][j][k]), DIR/grains.txt (shape x y z qw qx
//       qy qz vx vy vz wx wy wz), DIR/walls.txt (px py pz nx ny nz) of the active walls.
//   bench_dem export-spheres ASSEMBLY DIR
//       the state as spheres of each grain's equal-volume radius for LIGGGHTS: DIR/data.lmp
//       (atom_style sphere: id type diameter density x y z, and Velocities) and DIR/meta.txt.
#include <Eigen/Geometry>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "dem_bench_common.hpp"
#include "idem/core/error.hpp"
#include "idem/core/log.hpp"
#include "idem/core/parallel.hpp"
#include "idem/dem/run.hpp"
#include "idem/dem/timestep.hpp"

namespace fs = std::filesystem;
using namespace idem;
using namespace idem::bench;

namespace {

void usage() {
  std::fprintf(stderr,
               "usage: bench_dem info|prepare|throughput|export-yade|export-spheres ASSEMBLY ... (see the header of "
               "bench/bench_dem.cpp)\n");
  std::exit(1);
}

double automatic_step(dem::System& sys, bool analytic) {
  dem::TimeSettings t;
  dem::DemSettings s;
  s.analytic_spheres = analytic;
  dem::Runner r(sys, t, s);
  return r.time_step();
}

int cmd_info(const Args& a) {
  const std::string path = a.at(0, "ASSEMBLY");
  dem::System sys = load_system(path);
  size_t nodes = 0;
  for (const auto& s : sys.shapes) nodes += s.nodes.size();
  double rmax = 0, hmin = 1e300, hmax = 0;
  for (const auto& s : sys.shapes) {
    rmax = std::max(rmax, s.bounding_radius());
    hmin = std::min(hmin, s.phi.spacing());
    hmax = std::max(hmax, s.phi.spacing());
  }
  const double d = mean_diameter(sys);
  std::printf("grains=%zu\nshapes=%zu\nshape_nodes=%zu\nnodes_per_grain=%.6g\nmean_diameter=%.9g\n", sys.grains.size(),
              sys.shapes.size(), nodes, mean_nodes_per_grain(sys), d);
  std::printf("max_bounding_radius=%.9g\ngrid_spacing_min=%.6g\ngrid_spacing_max=%.6g\nvoxels_per_diameter=%.4g\n", rmax,
              hmin, hmax, d / hmax);
  std::printf("time_step=%.9g\ngate_x=%.9g\nfriction=%.6g\nnormal_stiffness=%.6g\nshear_stiffness=%.6g\n",
              automatic_step(sys, false), gate_x(sys), sys.material.friction, sys.material.normal_stiffness,
              sys.material.shear_stiffness);
  std::printf("global_damping=%.6g\ndensity=%.6g\n", sys.material.global_damping, sys.material.density);
  return 0;
}

int cmd_prepare(const Args& a) {
  const std::string in = a.at(0, "ASSEMBLY"), out = a.at(1, "OUT.h5");
  set_thread_count(static_cast<int>(a.integer("threads", 1)));
  io::Assembly asmb = io::read_assembly(in);
  dem::System sys = dem::system_from_assembly(asmb, Eigen::Vector3d(0, 0, -9.81));
  dem::TimeSettings t;
  t.end_time = a.num("time", 0.1);
  t.output_interval = t.end_time;
  dem::DemSettings s;
  s.observable_interval = 1000;
  dem::Runner r(sys, t, s);
  const dem::RunSummary sum = r.run("", "");
  for (size_t i = 0; i < sys.grains.size(); ++i) {
    const auto& g = sys.grains[i];
    asmb.position[i] = {g.position.x(), g.position.y(), g.position.z()};
    asmb.orientation[i] = {g.orientation.w(), g.orientation.x(), g.orientation.y(), g.orientation.z()};
    asmb.velocity[i] = {g.velocity.x(), g.velocity.y(), g.velocity.z()};
    asmb.angular_velocity[i] = {g.angular_velocity.x(), g.angular_velocity.y(), g.angular_velocity.z()};
  }
  fs::create_directories(fs::absolute(out).parent_path());
  io::write_assembly(out, asmb, {"", "", "bench_dem prepare", cat("prepared to t = ", t.end_time, " s"), in});
  std::fprintf(stderr, "bench_dem prepare: %s -> %s: %lld steps (t = %g s) in %.1f s\n", in.c_str(), out.c_str(),
               static_cast<long long>(sum.steps), sum.simulated, sum.wall_seconds);
  return 0;
}

int cmd_throughput(const Args& a) {
  const std::string path = a.at(0, "ASSEMBLY");
  const long steps = a.integer("steps", 2000);
  const long repeat = a.integer("repeat", 3);
  const bool analytic = a.has("analytic-spheres");
  const std::string label = a.str("label", fs::path(path).stem().string());
  const std::string solver = analytic ? "idem_analytic" : "idem";
  if (a.has("header"))
    std::printf(
        "solver,case,grains,nodes_per_grain,threads,steps,time_step_s,wall_s,grain_steps_per_s,node_checks_per_step,"
        "node_checks_per_s,contact_pairs_mean,contact_nodes_mean,repeat\n");
  for (double threads : a.list("threads", "1 2")) {
    set_thread_count(static_cast<int>(threads));
    for (long rep = 0; rep < repeat; ++rep) {
      dem::System sys = load_system(path);
      if (analytic) {
        const int marked = sphere_count(sys);
        if (rep == 0)
          std::fprintf(stderr, "bench_dem: --analytic-spheres: %d of %zu shapes of %s are spheres\n", marked,
                       sys.shapes.size(), path.c_str());
      }
      const double dt = a.has("time-step") ? a.num("time-step", 0) : automatic_step(sys, analytic);
      dem::TimeSettings t;
      t.time_step = dt;
      t.end_time = steps * dt;
      t.output_interval = t.end_time;
      dem::DemSettings s;
      s.analytic_spheres = analytic;
      s.force_time_step = a.has("time-step");
      s.observable_interval = 10;
      dem::Runner r(sys, t, s);
      if (a.has("node-skin")) r.engine().node_skin = a.num("node-skin", 0);
      const dem::RunSummary sum = r.run("", "");
      const auto& rec = r.recording();
      double pairs = 0, nodes = 0;
      const auto& vp = rec.observable_values[6];
      const auto& vn = rec.observable_values[5];
      for (size_t k = 1; k < vp.size(); ++k) {
        pairs += vp[k];
        nodes += vn[k];
      }
      const double samples = std::max<double>(1.0, vp.size() - 1.0);
      const double gs = sys.grains.size() * double(sum.steps) / sum.wall_seconds;
      std::printf("%s,%s,%zu,%s,%d,%lld,%s,%s,%s,%s,%s,%s,%s,%ld\n", solver.c_str(), label.c_str(), sys.grains.size(),
                  num(mean_nodes_per_grain(sys)).c_str(), static_cast<int>(threads), static_cast<long long>(sum.steps),
                  num(dt, 9).c_str(), num(sum.wall_seconds).c_str(), num(gs).c_str(),
                  num(double(sum.node_checks) / sum.steps).c_str(), num(double(sum.node_checks) / sum.wall_seconds).c_str(),
                  num(pairs / samples).c_str(), num(nodes / samples).c_str(), rep);
      std::fflush(stdout);
    }
  }
  return 0;
}

void write_meta(const fs::path& file, const dem::System& sys, double dt) {
  std::ofstream m(file);
  m.precision(17);
  m << "grains " << sys.grains.size() << "\nshapes " << sys.shapes.size() << "\ntime_step " << dt << "\ndensity "
    << sys.material.density << "\nfriction " << sys.material.friction << "\nnormal_stiffness "
    << sys.material.normal_stiffness << "\nshear_stiffness " << sys.material.shear_stiffness << "\nglobal_damping "
    << sys.material.global_damping << "\ngravity " << sys.gravity.z() << "\nnodes_per_grain " << mean_nodes_per_grain(sys)
    << "\nmean_diameter " << mean_diameter(sys) << "\n";
  double mass = 0, ymax = 0, zmax = 0, xmax = 0;
  for (const auto& g : sys.grains) {
    mass += g.mass;
    const double r = sys.shapes[g.shape].bounding_radius();
    xmax = std::max(xmax, g.position.x() + r);
    zmax = std::max(zmax, g.position.z() + r);
  }
  for (const auto& w : sys.walls)
    if (w.normal.y() < -0.5) ymax = w.point.y();
  m << "mean_mass " << mass / sys.grains.size() << "\nx_max " << xmax << "\ny_max " << ymax << "\nz_max " << zmax
    << "\ngate_x " << gate_x(sys) << "\n";
}

int cmd_export_yade(const Args& a) {
  const std::string path = a.at(0, "ASSEMBLY");
  const fs::path dir = a.at(1, "DIR");
  fs::create_directories(dir);
  dem::System sys = load_system(path);
  write_meta(dir / "meta.txt", sys, automatic_step(sys, false));
  std::ofstream shapes(dir / "shapes.txt");
  shapes.precision(17);
  for (size_t k = 0; k < sys.shapes.size(); ++k) {
    const auto& phi = sys.shapes[k].phi;
    const auto& n = phi.dims();
    shapes << k << ' ' << n[0] << ' ' << n[1] << ' ' << n[2] << ' ' << phi.origin().x() << ' ' << phi.origin().y() << ' '
           << phi.origin().z() << ' ' << phi.spacing() << ' ' << sys.shapes[k].nodes.size() << ' '
           << sys.shapes[k].volume << '\n';
    std::vector<double> v;
    v.reserve(static_cast<size_t>(n[0]) * n[1] * n[2]);
    for (int i = 0; i < n[0]; ++i)
      for (int j = 0; j < n[1]; ++j)
        for (int l = 0; l < n[2]; ++l) v.push_back(phi.at(i, j, l));
    std::ofstream f(dir / ("shape_" + std::to_string(k) + ".f64"), std::ios::binary);
    f.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(double)));
  }
  std::ofstream grains(dir / "grains.txt");
  grains.precision(17);
  for (const auto& g : sys.grains) {
    grains << g.shape << ' ' << g.position.x() << ' ' << g.position.y() << ' ' << g.position.z() << ' '
           << g.orientation.w() << ' ' << g.orientation.x() << ' ' << g.orientation.y() << ' ' << g.orientation.z() << ' '
           << g.velocity.x() << ' ' << g.velocity.y() << ' ' << g.velocity.z() << ' ' << g.angular_velocity.x() << ' '
           << g.angular_velocity.y() << ' ' << g.angular_velocity.z() << '\n';
  }
  std::ofstream walls(dir / "walls.txt");
  walls.precision(17);
  for (const auto& w : sys.walls) {
    if (!w.active || w.release_time >= 0) continue;  // the gate is released at t >= 0
    walls << w.point.x() << ' ' << w.point.y() << ' ' << w.point.z() << ' ' << w.normal.x() << ' ' << w.normal.y()
          << ' ' << w.normal.z() << '\n';
  }
  return 0;
}

int cmd_export_spheres(const Args& a) {
  const std::string path = a.at(0, "ASSEMBLY");
  const fs::path dir = a.at(1, "DIR");
  fs::create_directories(dir);
  dem::System sys = load_system(path);
  write_meta(dir / "meta.txt", sys, automatic_step(sys, false));
  std::ofstream d(dir / "data.lmp");
  d.precision(17);
  double ymax = 0;
  for (const auto& w : sys.walls)
    if (w.normal.y() < -0.5) ymax = w.point.y();
  double zmax = 0;
  for (const auto& g : sys.grains) zmax = std::max(zmax, g.position.z());
  const double dm = mean_diameter(sys);
  d << "LIGGGHTS data file: " << path << " as spheres of equal volume (bench_dem export-spheres)\n\n"
    << sys.grains.size() << " atoms\n1 atom types\n\n"
    << -5 * dm << ' ' << gate_x(sys) + 200 * dm << " xlo xhi\n"
    << -dm << ' ' << ymax + dm << " ylo yhi\n"
    << -5 * dm << ' ' << zmax + 20 * dm << " zlo zhi\n\nAtoms\n\n";
  for (size_t i = 0; i < sys.grains.size(); ++i) {
    const auto& g = sys.grains[i];
    const double R = std::cbrt(3.0 * sys.shapes[g.shape].volume / (4.0 * M_PI));
    d << i + 1 << " 1 " << 2 * R << ' ' << sys.material.density << ' ' << g.position.x() << ' ' << g.position.y() << ' '
      << g.position.z() << '\n';
  }
  d << "\nVelocities\n\n";
  for (size_t i = 0; i < sys.grains.size(); ++i) {
    const auto& g = sys.grains[i];
    d << i + 1 << ' ' << g.velocity.x() << ' ' << g.velocity.y() << ' ' << g.velocity.z() << ' '
      << g.angular_velocity.x() << ' ' << g.angular_velocity.y() << ' ' << g.angular_velocity.z() << '\n';
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) usage();
  log::set_tool_name("bench_dem");
  log::set_level(log::Level::kQuiet);
  const std::string cmd = argv[1];
  const Args a(argc, argv, 2);
  try {
    if (cmd == "info") return cmd_info(a);
    if (cmd == "prepare") return cmd_prepare(a);
    if (cmd == "throughput") return cmd_throughput(a);
    if (cmd == "export-yade") return cmd_export_yade(a);
    if (cmd == "export-spheres") return cmd_export_spheres(a);
  } catch (const Error& e) {
    std::fprintf(stderr, "bench_dem: %s\n", e.what());
    return static_cast<int>(e.code());
  }
  usage();
}
