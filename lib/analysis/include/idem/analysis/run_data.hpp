// A collapse run as analyze sees it: what simulate wrote into an H5MD run file (schema
// "idem/run", docs/file-formats.md; layout in lib/dem/src/run.cpp, Runner::write):
//
//   /particles/grains/{position,velocity,angular_velocity}/{step,time,value}
//                value [frame][n][3] (m, m/s, rad/s)
//   /observables/kinetic_energy_{x,z}/{step,time,value}      mean over grains of m v_x²/2, m v_z²/2 (J)
//   /parameters  attributes condition, morphology, mean_sphericity (Krumbein), mean_roundness,
//                friction, density, gravity [3], mean_diameter; datasets grain_mass (kg),
//                grain_diameter (m), wall_point, wall_normal [w][3], wall_release_time [w] (s)
//
// The collapse starts when the last released wall goes (the gate: at t = 0 for an assembly as
// made; later for a column first settled behind its gate, scene.wall_release_time.gate). The
// frames and energy samples before that are dropped and times count from it (collapse_start),
// so that frame 0 is the column at the gate's opening and t* = 0 its release, whatever came
// before.
//
// Everything is SI. A file that is not a run, or a run without grains or frames, is a
// SchemaError (exit 2) naming the file and what is missing.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace idem::analysis {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using Vec3 = std::array<double, 3>;

struct Wall {
  Vec3 point{0, 0, 0};   // m
  Vec3 normal{0, 0, 1};  // unit, towards the grains
  double release_time = -1;  // s; < 0: permanent (the column's gate has 0)
};

struct RunData {
  std::string path;       // the run file
  std::string name;       // how it is called in tables and plots ("M01_dry")
  std::string condition = "dry";  // dry | wet
  int morphology = 0;             // 1-20 for an assembly member, 0 for other scenes
  double mean_sphericity = kNaN;  // Krumbein (paper eq. 34); NaN when the run does not know it
  double mean_sphericity_wadell = kNaN;
  double mean_roundness = kNaN;   // Wadell (eq. 35)
  double friction = kNaN;
  double density = kNaN;          // kg/m³
  Vec3 gravity{0, 0, -9.81};      // m/s²
  double mean_diameter = kNaN;    // m, d of the paper (mean equivalent diameter)
  double time_step = kNaN;        // s
  double collapse_start = 0;      // s of simulated time: the last wall release (frames count from it)
  std::string config;             // the configuration the run was made with (root attribute `config`)
  std::vector<std::string> overrides;  // "scene.material.KEY: VALUE (assembly: …)" (/parameters/overrides)

  std::vector<double> grain_mass;      // kg, per grain
  std::vector<double> grain_diameter;  // m, equivalent diameter per grain
  std::vector<Wall> walls;

  // Frames: positions and velocities of every grain, grain-fastest ([frame * n + grain]).
  std::vector<double> frame_time;  // s
  std::vector<Vec3> position;      // m
  std::vector<Vec3> velocity;      // m/s
  std::vector<Vec3> angular_velocity;  // rad/s (lab frame)

  // The mean kinetic energy per grain (paper eq. 37), as sampled by simulate (every step by
  // default); from the frames' velocities when the file has no such observables.
  std::vector<double> energy_time;       // s
  std::vector<double> kinetic_energy_x;  // J, mean over grains of m v_x²/2
  std::vector<double> kinetic_energy_z;  // J, mean over grains of m v_z²/2

  size_t grains() const { return grain_mass.size(); }
  size_t frames() const { return frame_time.size(); }
  const Vec3& x(size_t frame, size_t grain) const { return position[frame * grains() + grain]; }
  const Vec3& v(size_t frame, size_t grain) const { return velocity[frame * grains() + grain]; }
  double mean_mass() const;  // kg, m of the paper
  double g() const;          // m/s², |gravity|
  double end_time() const { return frame_time.empty() ? 0.0 : frame_time.back(); }
};

// Reads a run file. SchemaError (exit 2) if it is not an idem/run file, holds no grains or no
// frames, or its datasets disagree in size; IoError if it cannot be opened.
RunData read_run(const std::string& path);
// The same checks and fields, without the frames' positions and velocities and the energies
// (frame_time is read): cheap, to check every input before the work starts.
RunData read_run_header(const std::string& path);

}  // namespace idem::analysis
