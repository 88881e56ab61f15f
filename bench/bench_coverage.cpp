// bench_coverage: the cost of the coupling's solid fraction (coupling::SolidCoverage::update,
// solid_fraction.hpp) on an assembly's grains in the wet tank, alone. Library only; not a test.
// It builds the grid a wet run of that assembly builds (coupling::tank_box and
// coupling.cells_per_diameter, the defaults of configs/wet.yaml) and recomputes every grain's
// coverage `repeats` times (reuse_tolerance = 0: the recompute path, whatever the grains' motion).
//
//   bench_coverage ASSEMBLY.h5 [--repeats 3] [--cells-per-diameter 8] [--subdivisions 4]
//                  [--rule corner_count|level_set_weighted] [--no-skip] [--shift 0.37]
//                  [--threads 1] [--header]
//
// --shift s: before each update after the first, every grain moves by s cells along x, y and z
// (a fraction of a cell, so that the grains cut the cells elsewhere and no update repeats the
// one before; the checksum then covers all the positions). --no-skip: skip_uniform_cells off.
// One CSV row on stdout:
//   grains,cells_x,cells_y,cells_z,subdivisions,rule,repeats,covered_cells,covered_faces,
//   examined,seconds_per_update,checksum
// covered_cells, covered_faces, examined: summed over the grains, last update; checksum: FNV-1a
// over the bits of every grain's cells (indices, fraction, halves), faces (axis, indices,
// fraction), volume and examined count in every update, so that two builds that give the same
// checksum on the same arguments computed the same coverage bit for bit. For instruction counts
// (independent of the machine's load) run it under valgrind --tool=callgrind with --threads 1.
#include <Eigen/Geometry>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

#include "dem_bench_common.hpp"
#include "idem/core/error.hpp"
#include "idem/core/log.hpp"
#include "idem/core/parallel.hpp"
#include "idem/core/timer.hpp"
#include "idem/coupling/coupled_run.hpp"
#include "idem/coupling/coupled_step.hpp"
#include "idem/coupling/solid_fraction.hpp"
#include "idem/dem/scene.hpp"
#include "idem/io/assembly_file.hpp"

using namespace idem;

namespace {

struct Hash {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
  template <class T>
  void add(const T& v) {
    bytes(&v, sizeof v);
  }
};

int run(const bench::Args& a) {
  const std::string path = a.at(0, "ASSEMBLY.h5");
  const io::Assembly assembly = io::read_assembly(path);
  dem::System system = dem::system_from_assembly(assembly, Eigen::Vector3d(0, 0, -9.81));
  coupling::CouplingOptions options;
  cfd::FluidOptions fluid;
  coupling::tank_box(fluid, system, options);
  coupling::apply_cells_per_diameter(fluid, system, a.num("cells-per-diameter", 8));
  coupling::SolidFractionOptions so;
  so.subdivisions = static_cast<int>(a.integer("subdivisions", 4));
  so.rule = coupling::parse_corner_rule(a.str("rule", "corner_count"), "--rule");
  so.skip_uniform_cells = !a.has("no-skip");
  so.reuse_tolerance = 0;
  coupling::SolidCoverage coverage(fluid.grid, so);
  const long repeats = std::max(1L, a.integer("repeats", 3));
  const double shift = a.num("shift", 0.37);
  const auto h = fluid.grid.spacing();
  Hash hash;
  double seconds = 0;
  std::size_t cells = 0, faces = 0, examined = 0;
  for (long r = 0; r < repeats; ++r) {
    if (r > 0)
      for (dem::Grain& g : system.grains) g.position += shift * Eigen::Vector3d(h[0], h[1], h[2]);
    Timer timer;
    coverage.update(system);
    seconds += timer.seconds();
    cells = faces = examined = 0;
    for (const coupling::GrainCoverage& c : coverage.grains()) {
      for (const coupling::CellFraction& f : c.cells) {
        hash.add(f.cell);
        hash.add(f.fraction);
        hash.add(f.half);
      }
      for (const coupling::FaceFraction& f : c.faces) {
        hash.add(f.axis);
        hash.add(f.face);
        hash.add(f.fraction);
      }
      hash.add(c.volume);
      hash.add(c.examined);
      cells += c.cells.size();
      faces += c.faces.size();
      examined += c.examined;
    }
  }
  if (a.has("header"))
    std::printf("grains,cells_x,cells_y,cells_z,subdivisions,rule,repeats,covered_cells,covered_faces,examined,"
                "seconds_per_update,checksum\n");
  std::printf("%zu,%d,%d,%d,%d,%s,%ld,%zu,%zu,%zu,%s,%016llx\n", system.grains.size(), fluid.grid.cells[0],
              fluid.grid.cells[1], fluid.grid.cells[2], so.subdivisions, coupling::corner_rule_name(so.rule), repeats,
              cells, faces, examined, bench::num(seconds / repeats).c_str(), static_cast<unsigned long long>(hash.h));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  log::set_tool_name("bench_coverage");
  log::set_level(log::Level::kQuiet);
  const bench::Args a(argc, argv, 1);
  set_thread_count(static_cast<int>(a.integer("threads", 1)));
  try {
    return run(a);
  } catch (const Error& e) {
    std::fprintf(stderr, "bench_coverage: %s\n", e.what());
    return static_cast<int>(e.code());
  }
}
