// Run files with known contents, written the way simulate writes them (io::H5mdWriter plus the
// /parameters group of lib/dem/src/run.cpp, Runner::write), for the analysis tests.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "idem/io/h5md.hpp"

namespace idem::test {

struct SyntheticRun {
  std::string condition = "dry";
  int morphology = 1;
  double sphericity = 0.8, roundness = 0.7, friction = 0.5, density = 2500;
  std::array<double, 3> gravity{0, 0, -9.81};
  std::vector<double> mass, diameter;  // per grain (kg, m)
  std::vector<double> times;           // s, one per frame
  std::vector<std::vector<std::array<double, 3>>> position, velocity;  // [frame][grain]
  std::vector<double> energy_time, energy_x, energy_z;  // observables (J); empty: none written
  std::string schema = "idem/run";
  bool parameters = true;  // write /parameters
  std::string config;      // the root attribute `config` (the resolved YAML of the run)
  std::vector<std::string> overrides;  // /parameters/overrides when non-empty
  double release_time = -1;  // s, of the one wall (a gate when >= 0; < 0: permanent)

  size_t grains() const { return mass.size(); }
  // A column of `n` grains of diameter `d` (density 2500) side by side along x, at rest at t = 0.
  static SyntheticRun row(size_t n, double d) {
    SyntheticRun r;
    const double m = 2500 * M_PI * d * d * d / 6;
    r.mass.assign(n, m);
    r.diameter.assign(n, d);
    r.times = {0.0};
    r.position.resize(1);
    r.velocity.resize(1);
    for (size_t i = 0; i < n; ++i) {
      r.position[0].push_back({(i + 0.5) * d, 0.5 * d, 0.5 * d});
      r.velocity[0].push_back({0, 0, 0});
    }
    return r;
  }
  // Appends a frame at time t with the given positions (velocities zero unless given).
  void add_frame(double t, const std::vector<std::array<double, 3>>& x,
                 std::vector<std::array<double, 3>> v = {}) {
    if (v.empty()) v.assign(x.size(), {0, 0, 0});
    times.push_back(t);
    position.push_back(x);
    velocity.push_back(v);
  }
};

inline void write_run(const std::filesystem::path& path, const SyntheticRun& r) {
  const size_t n = r.grains();
  io::H5mdWriter w(path.string(), {r.schema, "1.0", "test", r.config, ""}, n);
  for (size_t f = 0; f < r.times.size(); ++f) {
    io::ParticleFrame fr;
    fr.position = r.position[f];
    fr.velocity = r.velocity[f];
    fr.orientation.assign(n, {1, 0, 0, 0});
    fr.angular_velocity.assign(n, {0, 0, 0});
    w.write_frame(static_cast<std::int64_t>(f), r.times[f], fr);
  }
  for (size_t k = 0; k < r.energy_time.size(); ++k) {
    w.write_observable("kinetic_energy_x", static_cast<std::int64_t>(k), r.energy_time[k], r.energy_x[k], "J");
    w.write_observable("kinetic_energy_z", static_cast<std::int64_t>(k), r.energy_time[k], r.energy_z[k], "J");
  }
  if (r.parameters) {
    h5::Group p = w.file().root().require_group("parameters");
    p.set_attr("condition", r.condition);
    p.set_attr("morphology", static_cast<long>(r.morphology));
    p.set_attr("mean_sphericity", r.sphericity);
    p.set_attr("mean_sphericity_wadell", r.sphericity);
    p.set_attr("mean_roundness", r.roundness);
    p.set_attr("friction", r.friction);
    p.set_attr("density", r.density);
    p.set_attr("gravity", std::vector<double>(r.gravity.begin(), r.gravity.end()));
    double dsum = 0;
    for (double d : r.diameter) dsum += d;
    p.set_attr("mean_diameter", n ? dsum / n : 0.0);
    p.set_attr("time_step", 1e-5);
    p.write("grain_mass", r.mass, {"kg"});
    p.write("grain_diameter", r.diameter, {"m"});
    p.write("wall_point", std::vector<std::array<double, 3>>{{0, 0, 0}}, {"m"});
    p.write("wall_normal", std::vector<std::array<double, 3>>{{0, 0, 1}}, {"1"});
    p.write("wall_release_time", std::vector<double>{r.release_time}, {"s"});
    if (!r.overrides.empty()) p.write_strings("overrides", r.overrides);
  }
  w.commit();
}

}  // namespace idem::test
