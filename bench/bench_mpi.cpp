// Scaling of the decomposed DEM (issue 8; dem/domain.hpp): run under mpirun.
//
//   mpirun -n P bench_mpi run ASSEMBLY [--steps N] [--threads T] [--label L] [--header]
//                             [--state-out FILE] [--reference FILE] [--axes xyz|x|...]
//       N DEM steps of ASSEMBLY (the collapse column, or one advanced by `bench_dem prepare`) on P
//       ranks (P = 1: the serial engine, no domain; --axes: the axes the blocks are cut across,
//       simulate.decomposition_axes), one CSV row on stdout:
//         solver,case,ranks,threads,grains,steps,wall_s,grain_steps_per_s,compute_s_max,compute_s_mean,
//         halo_s_mean,exchange_s_mean,reduce_s_mean,ghosts_mean,owned_max,owned_mean,halo_bytes_per_step,
//         halo_messages_per_step,exchanges,migrated,exchange_bytes_per_exchange,max_position_error_m
//       compute = wall − halo − exchange − reduce on each rank (the halo and the reductions include the
//       wait for the slowest rank, i.e. the load imbalance); the byte and message counts are sent by
//       each rank, mean over ranks. --state-out writes the final positions (raw doubles), --reference
//       compares with such a file: max_position_error_m (0 when the trajectories agree bit for bit).
//
//   mpirun -n P bench_mpi poisson [--cells 480,12,515] [--repeat 5] [--threads T] [--header]
//       The pressure solve of the wet tank (the collapse's 480 x 12 x 515 cells, walls all round:
//       the singular case) by the serial "fft" solver (P = 1) or the z-slab MpiFftPoisson (P > 1),
//       the median of --repeat solves; one CSV row:
//         solver,cells,ranks,threads,seconds_per_solve,max_relative_difference
//       the difference against the serial solve of the same right-hand side on every rank (0: bit
//       for bit).
//
//   bench_mpi model MEASURED.csv [--ranks 64,512] [--grains-per-rank G]
//       The cost model from the rows of `run` (1 and 2 ranks of one case): per step
//         T(P) = c_g · N/P · λ + h(P) + r · log2(P) + x / k,
//       c_g the compute per grain-step (1 rank), λ the compute imbalance max/mean, h the halo per step
//       (an inner block of a column has two faces: the 2-rank figure per face, doubled), r the cost of one reduction
//       round (the 2-rank reductions are one round), x the cost of one exchange and k the steps
//       between exchanges; rows for strong scaling (the measured N) and weak scaling (G grains per rank).
#include <mpi.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>

#include "dem_bench_common.hpp"
#include "idem/core/error.hpp"
#include "idem/core/log.hpp"
#include "idem/core/mpi_env.hpp"
#include "idem/core/parallel.hpp"
#include "idem/cfd/poisson.hpp"
#include "idem/cfd/poisson_mpi.hpp"
#include "idem/core/random.hpp"
#include "idem/dem/domain.hpp"
#include "idem/dem/run.hpp"

namespace fs = std::filesystem;
using namespace idem;
using namespace idem::bench;

namespace {

void usage() {
  std::fprintf(stderr, "usage: mpirun -n P bench_mpi run ASSEMBLY ... | bench_mpi model MEASURED.csv (see bench/bench_mpi.cpp)\n");
  std::exit(1);
}

const char* kHeader =
    "solver,case,ranks,threads,grains,steps,wall_s,grain_steps_per_s,compute_s_max,compute_s_mean,halo_s_mean,"
    "exchange_s_mean,reduce_s_mean,ghosts_mean,owned_max,owned_mean,halo_bytes_per_step,halo_messages_per_step,"
    "exchanges,migrated,exchange_bytes_per_exchange,max_position_error_m";

int cmd_run(const Args& a, const mpi::Environment& env) {
  const std::string path = a.at(0, "ASSEMBLY");
  const long steps = a.integer("steps", 2000);
  set_thread_count(static_cast<int>(a.integer("threads", 1)));
  const std::string label = a.str("label", fs::path(path).stem().string());
  dem::System sys = load_system(path);
  const int n = static_cast<int>(sys.grains.size());
  dem::DemSettings settings;
  double dt;
  {
    dem::System probe = sys;
    dem::TimeSettings t;
    dt = dem::Runner(probe, t, settings).time_step();
  }
  dem::TimeSettings t;
  t.time_step = dt;
  t.end_time = steps * dt;
  t.output_interval = 1e-3;  // the production frame interval: its gathers are part of the cost
  dem::Runner runner(sys, t, settings);
  std::optional<dem::Domain> domain;
  if (env.size() > 1) {
    domain.emplace(n);
    const std::string axes = a.str("axes", "xyz");
    for (int k = 0; k < 3; ++k) domain->cut_axes[k] = axes.find("xyz"[k]) != std::string::npos;
    runner.set_domain(&*domain);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  const auto start = std::chrono::steady_clock::now();
  const dem::RunSummary sum = runner.run("", "");
  MPI_Barrier(MPI_COMM_WORLD);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  dem::DomainStats ds;
  double owned = n, ghosts = 0;
  if (domain) {
    ds = domain->stats();
    owned = static_cast<double>(domain->owned().size());
    ghosts = domain->ghosts();
  }
  const double comm = ds.seconds_halo + ds.seconds_exchange + ds.seconds_reduce;
  const double mine[] = {sum.wall_seconds - comm, ds.seconds_halo, ds.seconds_exchange, ds.seconds_reduce, ghosts, owned,
                         double(ds.halo_bytes), double(ds.halo_messages), double(ds.exchanges), double(ds.migrated),
                         double(ds.exchange_bytes)};
  constexpr int kFields = 11;
  std::vector<double> all(kFields * env.size());
  MPI_Gather(mine, kFields, MPI_DOUBLE, all.data(), kFields, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  if (env.rank() != 0) return 0;

  double error = NAN;
  std::vector<double> state;
  for (const auto& g : sys.grains) state.insert(state.end(), {g.position.x(), g.position.y(), g.position.z()});
  if (a.has("state-out")) {
    std::ofstream out(a.str("state-out"), std::ios::binary);
    out.write(reinterpret_cast<const char*>(state.data()), static_cast<std::streamsize>(state.size() * sizeof(double)));
  }
  if (a.has("reference")) {
    std::ifstream in(a.str("reference"), std::ios::binary);
    std::vector<double> ref(state.size());
    in.read(reinterpret_cast<char*>(ref.data()), static_cast<std::streamsize>(ref.size() * sizeof(double)));
    if (!in) throw IoError(cat(a.str("reference"), ": not a state of ", n, " grains"));
    error = 0;
    for (size_t k = 0; k < state.size(); ++k) error = std::max(error, std::fabs(state[k] - ref[k]));
  }
  const int P = env.size();
  auto col = [&](int f, bool max) {
    double v = max ? -1e300 : 0;
    for (int r = 0; r < P; ++r) v = max ? std::max(v, all[r * kFields + f]) : v + all[r * kFields + f] / P;
    return v;
  };
  if (a.has("header")) std::printf("%s\n", kHeader);
  const double ex = col(8, true);
  std::printf("idem,%s,%d,%ld,%d,%lld,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s\n", field(label).c_str(), P,
              a.integer("threads", 1), n, static_cast<long long>(sum.steps), num(wall).c_str(),
              num(sum.steps * double(n) / wall).c_str(), num(col(0, true)).c_str(), num(col(0, false)).c_str(),
              num(col(1, false)).c_str(), num(col(2, false)).c_str(), num(col(3, false)).c_str(),
              num(col(4, false)).c_str(), num(col(5, true)).c_str(), num(col(5, false)).c_str(),
              num(col(6, false) / sum.steps).c_str(), num(col(7, false) / sum.steps).c_str(), num(ex, 10).c_str(),
              num(col(9, false) * P, 10).c_str(), num(ex > 0 ? col(10, false) / ex : 0).c_str(), num(error, 3).c_str());
  return 0;
}

// ---------------------------------------------------------------------------- the Poisson solve

int cmd_poisson(const Args& a, const mpi::Environment& env) {
  const std::vector<double> c = a.list("cells", "480,12,515");
  if (c.size() != 3) throw ConfigError("--cells: three counts");
  set_thread_count(static_cast<int>(a.integer("threads", 1)));
  cfd::Grid grid;
  grid.cells = {int(c[0]), int(c[1]), int(c[2])};
  grid.lo = {0, 0, 0};
  grid.hi = {0.051, 0.00128, 0.0547};  // the tank's extent (m)
  const std::array<cfd::PoissonAxis, 3> axes{cfd::PoissonAxis::kNeumannNeumann, cfd::PoissonAxis::kNeumannNeumann,
                                             cfd::PoissonAxis::kNeumannNeumann};
  const std::size_t n = grid.cell_count(), plane = std::size_t(grid.cells[0]) * grid.cells[1];
  Rng rng(5);
  std::vector<double> b(n);
  double mean = 0;
  for (auto& x : b) mean += (x = rng.uniform(-1, 1));
  for (auto& x : b) x -= mean / n;
  auto serial = cfd::PoissonSolver::create("fft", grid, axes);
  std::copy(b.begin(), b.end(), serial->rhs());
  serial->solve();
  const std::vector<double> phi(serial->rhs(), serial->rhs() + n);
  const int repeat = static_cast<int>(a.integer("repeat", 5));
  std::vector<double> times;
  double diff = 0, scale = 0;
  for (double x : phi) scale = std::max(scale, std::fabs(x));
  std::optional<cfd::MpiFftPoisson> dist;
  if (env.size() > 1) dist.emplace(grid, axes);
  for (int r = 0; r < repeat; ++r) {
    double* rhs = dist ? dist->rhs() : serial->rhs();
    const std::size_t first = dist ? std::size_t(dist->z0()) * plane : 0;
    const std::size_t count = dist ? std::size_t(dist->nz_local()) * plane : n;
    std::copy(b.begin() + first, b.begin() + first + count, rhs);
    MPI_Barrier(MPI_COMM_WORLD);
    const auto t0 = std::chrono::steady_clock::now();
    if (dist) dist->solve();
    else serial->solve();
    MPI_Barrier(MPI_COMM_WORLD);
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    for (std::size_t m = 0; m < count; ++m) diff = std::max(diff, std::fabs(rhs[m] - phi[first + m]));
  }
  double all = 0;
  MPI_Allreduce(&diff, &all, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  if (env.rank() != 0) return 0;
  if (a.has("header")) std::printf("solver,cells,ranks,threads,seconds_per_solve,max_relative_difference\n");
  std::printf("%s,%dx%dx%d,%d,%ld,%s,%s\n", dist ? "MpiFftPoisson" : "fft", grid.cells[0], grid.cells[1], grid.cells[2],
              env.size(), a.integer("threads", 1), num(median(times)).c_str(), num(all / scale, 3).c_str());
  return 0;
}

// ---------------------------------------------------------------------------- the cost model

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  return out;
}

int cmd_model(const Args& a) {
  std::ifstream in(a.at(0, "MEASURED.csv"));
  if (!in) throw IoError(cat(a.at(0, "MEASURED.csv"), ": cannot read"));
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> head = split(line);
  auto index = [&](const std::string& name) {
    for (size_t k = 0; k < head.size(); ++k)
      if (head[k] == name) return k;
    throw IoError(cat("no column ", name, " in the measured CSV"));
  };
  std::map<int, std::vector<std::string>> rows;  // by rank count: the last row of each
  while (std::getline(in, line))
    if (!line.empty()) {
      auto r = split(line);
      rows[std::atoi(r[index("ranks")].c_str())] = r;
    }
  if (!rows.count(1) || !rows.count(2)) throw IoError("the model needs a 1-rank and a 2-rank row of one case");
  auto v = [&](int ranks, const std::string& c) { return std::atof(rows[ranks][index(c)].c_str()); };
  const double N = v(1, "grains"), steps1 = v(1, "steps"), steps2 = v(2, "steps");
  const double cg = v(1, "wall_s") / (steps1 * N);                 // s per grain-step
  // The work imbalance as measured (the re-cut balances work, not grain counts).
  const double imbalance = v(2, "compute_s_max") / v(2, "compute_s_mean");
  const double halo_face = v(2, "halo_s_mean") / steps2;           // one face (each of 2 ranks has one)
  const double ghosts_face = v(2, "ghosts_mean");
  const double round = v(2, "reduce_s_mean") / steps2;             // one round of the reductions per step
  const double exchanges = v(2, "exchanges");
  const double per_exchange = exchanges > 0 ? v(2, "exchange_s_mean") / exchanges : 0;
  const double interval = exchanges > 0 ? steps2 / exchanges : steps2;
  const double cutoff_note = ghosts_face;
  std::printf(
      "scaling,ranks,grains,grains_per_rank,compute_s_per_step,halo_s_per_step,reduce_s_per_step,exchange_s_per_step,"
      "total_s_per_step,efficiency,note\n");
  auto row = [&](const char* kind, double P, double grains) {
    const double compute = cg * grains / P * (P > 1 ? imbalance : 1.0);
    const double halo = P > 1 ? (P > 2 ? 2 : 1) * halo_face : 0;
    const double reduce = P > 1 ? round * std::log2(P) : 0;
    const double exch = P > 1 ? per_exchange / interval : 0;
    const double total = compute + halo + reduce + exch;
    const double ideal = cg * grains / P;
    std::printf("%s,%g,%g,%g,%s,%s,%s,%s,%s,%s,%s\n", kind, P, grains, grains / P, num(compute).c_str(), num(halo).c_str(),
                num(reduce).c_str(), num(exch).c_str(), num(total).c_str(), num(ideal / total, 3).c_str(),
                grains / P < 2 * cutoff_note ? "blocks thinner than their ghost layers" : "");
  };
  const std::vector<double> ranks = a.list("ranks", "1,2,64,512");
  const double G = a.num("grains-per-rank", N / 2);
  for (double P : ranks) row("strong", P, N);
  for (double P : ranks) row("weak", P, G * P);
  std::fprintf(stderr,
               "bench_mpi model: c_g %.3g s per grain-step, imbalance %.3f, halo %.3g s per face-step (%.0f ghosts), "
               "reduction round %.3g s, exchange %.3g s every %.0f steps\n",
               cg, imbalance, halo_face, ghosts_face, round, per_exchange, interval);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) usage();
  log::set_tool_name("bench_mpi");
  log::set_level(log::Level::kQuiet);
  const std::string cmd = argv[1];
  const Args a(argc, argv, 2);
  try {
    if (cmd == "model") return cmd_model(a);
    if (cmd == "run") {
      mpi::Environment env(true);
      return cmd_run(a, env);
    }
    if (cmd == "poisson") {
      mpi::Environment env(true);
      return cmd_poisson(a, env);
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "bench_mpi: %s\n", e.what());
    return static_cast<int>(e.code());
  }
  usage();
}
