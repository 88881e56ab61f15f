#include "idem/analysis/run_data.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>

#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"
#include "idem/io/h5.hpp"
#include "idem/io/schema.hpp"

namespace idem::analysis {

namespace fs = std::filesystem;

double RunData::mean_mass() const {
  if (grain_mass.empty()) return kNaN;
  return std::accumulate(grain_mass.begin(), grain_mass.end(), 0.0) / grain_mass.size();
}

double RunData::g() const { return std::sqrt(gravity[0] * gravity[0] + gravity[1] * gravity[1] + gravity[2] * gravity[2]); }

namespace {

// A [frame][n][3] particle series: its times and values.
void read_series(const h5::Group& grains, const std::string& name, size_t n, std::vector<double>& time,
                 std::vector<Vec3>& value) {
  if (!grains.has(name)) throw SchemaError(grains.where(name) + ": missing (not a run made by simulate?)");
  const h5::Group g = grains.group(name);
  std::vector<hsize_t> shape;
  std::vector<double> flat = g.read<double>("value", &shape);
  if (shape.size() != 3 || shape[1] != n || shape[2] != 3)
    throw SchemaError(cat(g.where("value"), ": shape is not [frames][", n, "][3] (", n,
                          " grains in /parameters/grain_mass)"));
  time = g.read<double>("time");
  if (time.size() != shape[0])
    throw SchemaError(cat(g.where("time"), ": ", time.size(), " times for ", shape[0], " frames"));
  value.resize(flat.size() / 3);
  for (size_t k = 0; k < value.size(); ++k) value[k] = {flat[3 * k], flat[3 * k + 1], flat[3 * k + 2]};
  for (size_t k = 0; k < flat.size(); ++k)
    if (!std::isfinite(flat[k]))
      throw SchemaError(cat(g.where("value"), ": holds a non-finite value (frame ", k / (3 * n), ", grain ",
                            (k / 3) % n, "): corrupt or failed run"));
}

double optional_number(const h5::Group& p, const std::string& name) {
  if (!p.has_attr(name)) return kNaN;
  const double v = p.attr_double(name);
  return v < 0 ? kNaN : v;  // simulate writes -1 for "unknown"
}

}  // namespace

namespace {

// Everything but the frames' values and the energies, from an open run file.
RunData read_header(const h5::File& file, const std::string& path) {
  const h5::Group& root = file.root();
  RunData r;
  r.path = path;
  r.name = fs::path(path).stem().string();

  if (!root.has("parameters"))
    throw SchemaError(cat(path, ": no /parameters group (written by simulate with every run); rerun simulate"));
  const h5::Group p = root.group("parameters");
  auto required = [&](const std::string& name) {
    if (!p.has_attr(name))
      throw SchemaError(cat(p.where(), ": missing attribute '", name,
                            "' (an older simulate? rerun simulate to make this run again)"));
  };
  for (const char* a : {"condition", "morphology", "mean_sphericity", "mean_roundness", "friction", "density", "gravity"})
    required(a);
  r.condition = p.attr_string("condition");
  if (r.condition != "dry" && r.condition != "wet")
    throw SchemaError(cat(p.where(), ": condition is '", r.condition, "', expected dry or wet"));
  r.morphology = static_cast<int>(p.attr_double("morphology"));
  r.mean_sphericity = optional_number(p, "mean_sphericity");
  r.mean_sphericity_wadell = optional_number(p, "mean_sphericity_wadell");
  r.mean_roundness = optional_number(p, "mean_roundness");
  r.friction = p.attr_double("friction");
  r.density = p.attr_double("density");
  r.time_step = optional_number(p, "time_step");
  if (root.has_attr("config")) r.config = root.attr_string("config");
  if (p.has("overrides")) r.overrides = p.read_strings("overrides");
  const auto g = p.attr_doubles("gravity");
  if (g.size() != 3) throw SchemaError(cat(p.where(), ": attribute 'gravity' has ", g.size(), " values, expected 3"));
  r.gravity = {g[0], g[1], g[2]};

  if (!p.has("grain_mass")) throw SchemaError(cat(p.where("grain_mass"), ": missing; rerun simulate"));
  r.grain_mass = p.read<double>("grain_mass", nullptr, 1);
  const size_t n = r.grain_mass.size();
  if (n == 0) throw SchemaError(cat(path, ": the run holds no grains; nothing to analyse"));
  for (double m : r.grain_mass)
    if (!(m > 0) || !std::isfinite(m)) throw SchemaError(cat(p.where("grain_mass"), ": a mass is not positive"));
  if (p.has("grain_diameter")) {
    r.grain_diameter = p.read<double>("grain_diameter", nullptr, 1);
    if (r.grain_diameter.size() != n)
      throw SchemaError(cat(p.where("grain_diameter"), ": ", r.grain_diameter.size(), " values for ", n, " grains"));
  } else {
    // The paper's d_s = 2 (3 m / (4 π ρ))^(1/3) (its section 3).
    for (double m : r.grain_mass) r.grain_diameter.push_back(2.0 * std::cbrt(3.0 * m / (4.0 * M_PI * r.density)));
  }
  r.mean_diameter = p.has_attr("mean_diameter") ? p.attr_double("mean_diameter")
                                                 : std::accumulate(r.grain_diameter.begin(), r.grain_diameter.end(), 0.0) / n;
  if (!(r.mean_diameter > 0)) throw SchemaError(cat(p.where(), ": mean_diameter is not positive"));

  if (p.has("wall_point") && p.has("wall_normal") && p.has("wall_release_time")) {
    const auto wp = p.read_rows<double, 3>("wall_point");
    const auto wn = p.read_rows<double, 3>("wall_normal");
    const auto wr = p.read<double>("wall_release_time");
    if (wn.size() != wp.size() || wr.size() != wp.size())
      throw SchemaError(cat(p.where(), ": wall_point, wall_normal and wall_release_time differ in length"));
    for (size_t w = 0; w < wp.size(); ++w) r.walls.push_back({wp[w], wn[w], wr[w]});
  }

  if (!root.has("particles/grains/position/value") || !root.has("particles/grains/position/time"))
    throw SchemaError(cat(path, ": no /particles/grains/position/{time,value} (not a run made by simulate?)"));
  const h5::Group grains = root.group("particles/grains");
  const auto shape = grains.shape("position/value");
  if (shape.size() != 3 || shape[1] != n || shape[2] != 3)
    throw SchemaError(cat(grains.where("position/value"), ": shape is not [frames][", n, "][3]"));
  if (shape[0] == 0) throw SchemaError(cat(path, ": the run holds no frames; nothing to analyse"));
  r.frame_time = grains.read<double>("position/time", nullptr, 1);
  if (r.frame_time.size() != shape[0])
    throw SchemaError(cat(grains.where("position/time"), ": ", r.frame_time.size(), " times for ", shape[0], " frames"));
  return r;
}

// The first index of `time` at or after t0 (within half a time step, or 1e-9 s without one).
size_t first_at(const std::vector<double>& time, double t0, double time_step) {
  const double slack = std::isfinite(time_step) && time_step > 0 ? 0.5 * time_step : 1e-9;
  size_t k = 0;
  while (k < time.size() && time[k] < t0 - slack) ++k;
  return k;
}

// The header's rule: the collapse starts at the last release of a released wall (0 without one).
// Drops the frames (frame_time and the per-frame series, n values each, when read) and the
// energy samples before it and counts times from it; SchemaError when the run ends before it.
void start_at_collapse(RunData& r) {
  for (const Wall& w : r.walls)
    if (w.release_time > 0) r.collapse_start = std::max(r.collapse_start, w.release_time);
  if (r.collapse_start <= 0) return;
  const size_t drop = first_at(r.frame_time, r.collapse_start, r.time_step);
  if (drop >= r.frame_time.size())
    throw SchemaError(cat(r.path, ": the run ends (t = ", r.frame_time.back(), " s) before its gate opens (t = ",
                          r.collapse_start, " s): there is no collapse to analyse; run it past the release"));
  const size_t n = r.grains(), drop_energy = first_at(r.energy_time, r.collapse_start, r.time_step);
  r.frame_time.erase(r.frame_time.begin(), r.frame_time.begin() + drop);
  for (std::vector<Vec3>* v : {&r.position, &r.velocity, &r.angular_velocity})
    if (!v->empty()) v->erase(v->begin(), v->begin() + drop * n);
  for (std::vector<double>* v : {&r.energy_time, &r.kinetic_energy_x, &r.kinetic_energy_z})
    v->erase(v->begin(), v->begin() + drop_energy);
  for (double& t : r.frame_time) t -= r.collapse_start;
  for (double& t : r.energy_time) t -= r.collapse_start;
}

}  // namespace

RunData read_run_header(const std::string& path) {
  h5::File file = h5::File::open(path, schema::kRun.name, schema::kRun.major);
  RunData r = read_header(file, path);
  start_at_collapse(r);
  return r;
}

RunData read_run(const std::string& path) {
  h5::File file = h5::File::open(path, schema::kRun.name, schema::kRun.major);
  RunData r = read_header(file, path);
  const h5::Group& root = file.root();
  const size_t n = r.grains();
  const h5::Group grains = root.group("particles/grains");
  read_series(grains, "position", n, r.frame_time, r.position);
  std::vector<double> vtime;
  read_series(grains, "velocity", n, vtime, r.velocity);
  if (vtime.size() != r.frame_time.size())
    throw SchemaError(cat(grains.where("velocity"), ": ", vtime.size(), " frames, position has ", r.frame_time.size()));
  read_series(grains, "angular_velocity", n, vtime, r.angular_velocity);
  if (vtime.size() != r.frame_time.size())
    throw SchemaError(cat(grains.where("angular_velocity"), ": ", vtime.size(), " frames, position has ",
                          r.frame_time.size()));

  const bool have_energy = root.has("observables/kinetic_energy_x/value") && root.has("observables/kinetic_energy_z/value");
  if (have_energy) {
    const h5::Group obs = root.group("observables");
    r.energy_time = obs.read<double>("kinetic_energy_x/time", nullptr, 1);
    r.kinetic_energy_x = obs.read<double>("kinetic_energy_x/value", nullptr, 1);
    r.kinetic_energy_z = obs.read<double>("kinetic_energy_z/value", nullptr, 1);
    if (r.kinetic_energy_x.size() != r.energy_time.size() || r.kinetic_energy_z.size() != r.energy_time.size())
      throw SchemaError(cat(obs.where(), ": kinetic_energy_x and kinetic_energy_z differ in length from their time"));
  }
  if (r.energy_time.empty()) {
    // Eq. 37 from the frames: coarser in time than the observables, but the same quantity.
    for (size_t f = 0; f < r.frames(); ++f) {
      double ex = 0, ez = 0;
      for (size_t i = 0; i < n; ++i) {
        ex += 0.5 * r.grain_mass[i] * r.v(f, i)[0] * r.v(f, i)[0];
        ez += 0.5 * r.grain_mass[i] * r.v(f, i)[2] * r.v(f, i)[2];
      }
      r.energy_time.push_back(r.frame_time[f]);
      r.kinetic_energy_x.push_back(ex / n);
      r.kinetic_energy_z.push_back(ez / n);
    }
  }
  start_at_collapse(r);
  return r;
}

}  // namespace idem::analysis
