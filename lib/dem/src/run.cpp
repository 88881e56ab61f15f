#include "idem/dem/run.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "idem/core/check.hpp"
#include "idem/core/error.hpp"
#include "idem/core/interrupt.hpp"
#include "idem/core/log.hpp"
#include "idem/core/progress.hpp"
#include "idem/core/strings.hpp"
#include "idem/core/timer.hpp"
#include "idem/dem/domain.hpp"
#include "idem/dem/timestep.hpp"

namespace idem::dem {

using config::Range;

const config::OptionTable<DemSettings>& DemSettings::options() {
  using O = DemSettings;
  static const config::OptionTable<O> table{
      {
          {"safety", &O::safety, {"", Range::open_closed(0, 1), "automatic time step as a fraction of the critical 2/omega"}},
          {"expected_contact_nodes", &O::expected_contact_nodes,
           {"", Range::at_least(1), "contact nodes per side assumed for the automatic time step"}},
          {"force_time_step", &O::force_time_step, {"", {}, "accept a time_step beyond the stable limit"}},
          {"checkpoint_interval", &O::checkpoint_interval,
           {"min", Range::non_negative(), "wall-clock minutes between checkpoints; 0: none"}},
          {"observable_interval", &O::observable_interval,
           {"steps", Range::at_least(1), "steps between observable samples"}},
          {"analytic_spheres", &O::analytic_spheres, {"", {}, "exact sphere-sphere contact for exact spheres (opt-in)"}},
          {"energy_growth_tolerance", &O::energy_growth_tolerance,
           {"", Range::positive(), "allowed growth of mechanical energy, fraction of the energy in play"}},
          {"check_interval", &O::check_interval, {"steps", Range::at_least(1), "steps between energy checks"}},
          {"rebalance_tolerance", &O::rebalance_tolerance,
           {"", Range::non_negative(), "MPI runs: re-cut the blocks when a rank's work exceeds (1 + this) x the mean"}},
          {"decomposition_axes", &O::decomposition_axes,
           {"", {}, "MPI runs: the axes the bisection cuts across: xyz (blocks) or one of them (slabs), e.g. x"}},
      },
      {
          {"decomposition_axes", [](const O& o) -> std::string {
             if (!o.decomposition_axes.empty() && o.decomposition_axes.find_first_not_of("xyz") == std::string::npos)
               return "";
             return cat("expected letters among x, y, z (e.g. xyz, xz, x), got '", o.decomposition_axes, "'");
           }},
      }};
  return table;
}

void DemSettings::read(config::Section& root) {
  config::Section s = root.section("simulate");
  options().read(s, *this);
}

void DemSettings::check() const { options().check(*this, "simulate"); }

namespace {
std::string partner_name(int p) { return p >= 0 ? cat("grain ", p) : cat("wall ", -p - 1); }
}  // namespace

Runner::Runner(System& system, const TimeSettings& time, const DemSettings& settings)
    : sys_(system), time_(time), settings_(settings), engine_(system) {
  settings_.check();
  engine_.contact_model().analytic_spheres = settings.analytic_spheres;
  if (settings.analytic_spheres) {
    // An analytic sphere is a sphere in its inertia too (0.4 m R², isotropic), so its rotation
    // is the closed-form one of a spherical top (free_rotation).
    for (auto& g : sys_.grains) {
      const Shape& s = sys_.shapes[g.shape];
      if (!s.sphere_radius || g.fixed) continue;
      g.update_derived();
      const Eigen::Vector3d omega = g.angular_velocity;
      g.inertia = Eigen::Vector3d::Constant(0.4 * g.mass * *s.sphere_radius * *s.sphere_radius);
      g.set_angular_velocity(omega);
    }
  }
  const TimeStep ts = stable_time_step(sys_, settings_.expected_contact_nodes, settings_.safety);
  critical_ = ts.critical;
  if (time_.time_step) {
    dt_ = *time_.time_step;
    if (dt_ > critical_ && !settings_.force_time_step)
      throw ConfigError(cat("simulate.time_step = ", dt_, " s is beyond the stable limit ", critical_,
                            " s (2/omega of the stiffest contact: ", ts.reason,
                            "); use a smaller step, 'auto', or set simulate.force_time_step: true"));
  } else {
    dt_ = ts.chosen;
  }
  if (!std::isfinite(dt_)) dt_ = std::min(time_.output_interval, time_.end_time) / 10.0;
  for (auto& g : sys_.grains) g.update_derived();
  start_position_.clear();
  for (const auto& g : sys_.grains) start_position_.push_back(g.position);
  rec_.observable_names = {"kinetic_energy_x",       "kinetic_energy_y", "kinetic_energy_z",
                           "kinetic_energy_rotational", "max_overlap",  "contact_nodes",
                           "contact_pairs",           "elastic_energy"};
  rec_.observable_units = {"J", "J", "J", "J", "m", "1", "1", "J"};
  rec_.observable_values.assign(rec_.observable_names.size(), {});
}

void Runner::set_domain(Domain* domain) {
  domain_ = domain;
  engine_.set_domain(domain);
  if (domain) domain->begin(sys_);
}

namespace {
// f(i) for the grains this runner integrates: all of them, or the rank's owned ones.
template <class F>
void for_grains(const System& sys, const Domain* domain, F&& f) {
  if (domain) {
    for (int i : domain->owned()) f(i);
  } else {
    for (int i = 0; i < static_cast<int>(sys.grains.size()); ++i) f(i);
  }
}
}  // namespace

double Runner::mechanical_energy() const {
  double e = stats_.elastic_energy, grains = 0;
  for_grains(sys_, domain_, [&](int i) {
    const Grain& g = sys_.grains[i];
    grains += g.kinetic_energy() - g.mass * sys_.gravity.dot(g.position - start_position_[i]);
  });
  if (domain_) domain_->reduce_sum(&grains, 1);
  return e + grains;
}

double Runner::synchronized_energy() const {
  // At the start of the step just taken: saved_ holds positions, half-step velocity and momentum.
  double e = stats_.elastic_energy, grains = 0;
  for_grains(sys_, domain_, [&](int i) {
    const Grain& g = sys_.grains[i];
    const Eigen::Vector3d v = 0.5 * (saved_[i].velocity + g.velocity);
    const Eigen::Vector3d l = 0.5 * (saved_[i].body_momentum + g.body_momentum);
    grains += 0.5 * g.mass * v.squaredNorm() + 0.5 * l.cwiseAbs2().cwiseQuotient(g.inertia).sum() -
              g.mass * sys_.gravity.dot(saved_[i].position - start_position_[i]);
  });
  if (domain_) domain_->reduce_sum(&grains, 1);
  return e + grains;
}

void Runner::reduce_step(double external_power) {
  stats_ = engine_.stats();
  power_ = engine_.wall_power() + external_power;
  double k[4] = {0, 0, 0, 0};
  nonfinite_ = -1;
  for_grains(sys_, domain_, [&](int i) {
    const Grain& g = sys_.grains[i];
    k[0] += 0.5 * g.mass * g.velocity.x() * g.velocity.x();
    k[1] += 0.5 * g.mass * g.velocity.y() * g.velocity.y();
    k[2] += 0.5 * g.mass * g.velocity.z() * g.velocity.z();
    k[3] += 0.5 * g.body_momentum.cwiseAbs2().cwiseQuotient(g.inertia).sum();
    if (nonfinite_ < 0 && (!g.position.allFinite() || !g.velocity.allFinite() || !g.body_momentum.allFinite()))
      nonfinite_ = i;
  });
  if (domain_) {
    double v[] = {k[0], k[1], k[2], k[3], double(stats_.contact_nodes), double(stats_.contact_pairs),
                  stats_.elastic_energy, double(stats_.node_checks), power_, nonfinite_ >= 0 ? 1.0 : 0.0,
                  interrupt_requested() ? 1.0 : 0.0};
    domain_->reduce_sum(v, 11);
    for (int a = 0; a < 4; ++a) k[a] = v[a];
    stats_.contact_nodes = static_cast<int>(v[4]);
    stats_.contact_pairs = static_cast<int>(v[5]);
    stats_.elastic_energy = v[6];
    stats_.node_checks = static_cast<std::uint64_t>(v[7]);
    power_ = v[8];
    domain_->reduce_max(stats_.max_overlap, stats_.max_overlap_grain, stats_.max_overlap_partner);
    if (v[9] > 0) {  // some rank has a non-finite grain: the first of the lowest such rank
      double bad = nonfinite_ >= 0 ? 1.0 : 0.0;
      int unused = 0;
      domain_->reduce_max(bad, nonfinite_, unused);
    }
    if (v[10] > 0) {  // an interrupt on any rank stops every rank here, at the same step
      set_interrupt_requested(true);
      throw Interrupted();
    }
  }
  for (int a = 0; a < 4; ++a) kinetic_[a] = k[a];
}

void Runner::record_frame() {
  if (domain_) {
    domain_->gather_to_root(sys_);
    if (!domain_->root()) {  // the recording is rank 0's; the others keep the frame times
      rec_.frame_step.push_back(engine_.step_count);
      rec_.frame_time.push_back(engine_.time);
      rec_.frames.emplace_back();
      return;
    }
  }
  io::ParticleFrame f;
  for (const auto& g : sys_.grains) {
    f.position.push_back({g.position.x(), g.position.y(), g.position.z()});
    f.orientation.push_back({g.orientation.w(), g.orientation.x(), g.orientation.y(), g.orientation.z()});
    f.velocity.push_back({g.velocity.x(), g.velocity.y(), g.velocity.z()});
    f.angular_velocity.push_back({g.angular_velocity.x(), g.angular_velocity.y(), g.angular_velocity.z()});
  }
  rec_.frame_step.push_back(engine_.step_count);
  rec_.frame_time.push_back(engine_.time);
  rec_.frames.push_back(std::move(f));
}

void Runner::record_observables() {
  const double n = std::max<size_t>(sys_.grains.size(), 1);
  const double ex = kinetic_[0], ey = kinetic_[1], ez = kinetic_[2], er = kinetic_[3];
  const auto& s = stats_;
  const double values[] = {ex / n, ey / n, ez / n, er / n, s.max_overlap, double(s.contact_nodes),
                           double(s.contact_pairs), s.elastic_energy};
  rec_.observable_step.push_back(engine_.step_count);
  rec_.observable_time.push_back(engine_.time);
  for (size_t k = 0; k < rec_.observable_values.size(); ++k) rec_.observable_values[k].push_back(values[k]);
}

void Runner::check_overlap() const {
  auto when = [&] { return cat("step ", engine_.step_count, " (t = ", engine_.time, " s)"); };
  const ContactStats& s = stats_;
  if (s.max_overlap > 0 && s.max_overlap_grain >= 0) {
    const int partner = s.max_overlap_partner;
    double limit;
    if (partner >= 0) {
      const Shape& sh = sys_.shapes[sys_.grains[partner].shape];
      limit = sh.phi.band() > 0 ? 0.95 * sh.phi.band() : 0.25 * sh.equivalent_diameter;
    } else {
      limit = 0.25 * sys_.shapes[sys_.grains[s.max_overlap_grain].shape].equivalent_diameter;
    }
    if (s.max_overlap > limit)
      throw NumericalError(cat("grain ", s.max_overlap_grain, " overlaps ", partner_name(partner), " by ",
                               s.max_overlap, " m at ", when(), ", beyond the level set's band (", limit,
                               " m): the contact cannot be resolved. Likely cause: ",
                               engine_.step_count <= 1 ? "grains placed overlapping at t = 0"
                                                       : "a time step too large for the impact speed and stiffness"));
  }
}

void Runner::check_state(double budget) {
  auto when = [&] { return cat("step ", engine_.step_count, " (t = ", engine_.time, " s)"); };
  if (nonfinite_ >= 0)  // reduce_step found it (on every rank when decomposed)
    throw NumericalError(cat("grain ", nonfinite_, " has a non-finite position or velocity at ", when(),
                             ": the time step (", dt_, " s) is probably beyond the stable limit (", critical_,
                             " s) or the contact stiffness too high"));
  check_overlap();
  if (engine_.step_count % settings_.check_interval == 0 && saved_.size() == sys_.grains.size()) {
    const double growth = synchronized_energy() - energy0_ - work_at_step_start_;
    if (growth > settings_.energy_growth_tolerance * budget && growth > 1e-30) {
      int fastest = 0, unused = 0;
      double kmax = -1;
      for_grains(sys_, domain_, [&](int i) {
        if (sys_.grains[i].kinetic_energy() > kmax) {
          kmax = sys_.grains[i].kinetic_energy();
          fastest = i;
        }
      });
      if (domain_) domain_->reduce_max(kmax, fastest, unused);
      throw NumericalError(cat("mechanical energy grew by ", growth, " J without a source at ", when(),
                               " (budget ", budget, " J); the most energetic grain is ", fastest,
                               ". Likely cause: the time step (", dt_, " s, critical ", critical_,
                               " s) is too large for the contact stiffness"));
    }
  }
}

std::int64_t Runner::total_steps() const {
  return static_cast<std::int64_t>(std::ceil(time_.end_time / dt_ - 1e-9));
}

void Runner::start() {
  wall_.restart();
  since_checkpoint_.restart();
  if (engine_.step_count != 0) return;  // restored: the checkpoint holds t = 0's records
  engine_.compute_forces(dt_);  // forces and stats at t = 0 for the first frame
  reduce_step(0);
  check_overlap();
  energy0_ = mechanical_energy();
  // compute_forces advanced the shear histories by one increment; start them afresh.
  engine_.history().clear();
  record_frame();
  record_observables();
  next_frame_ = 1;
}

void Runner::advance() {
  const std::int64_t total = total_steps();
  // Energy checks use the state at the start of the step: positions and contacts there, and
  // the velocity there, the mean of the half-step velocities before and after (leapfrog's
  // v(t − Δt/2) alone is first-order off, which a strong transient shows as spurious growth).
  const bool checking = (engine_.step_count + 1) % settings_.check_interval == 0;
  if (checking) {
    saved_.resize(sys_.grains.size());
    for_grains(sys_, domain_, [&](int i) {
      saved_[i] = {sys_.grains[i].position, sys_.grains[i].velocity, sys_.grains[i].body_momentum};
    });
  }
  // Work of external forces and moving walls over this step, at the mid-step velocities.
  engine_.step(dt_);
  double external = 0;
  if (has_external_)
    for_grains(sys_, domain_, [&](int i) {
      const Grain& g = sys_.grains[i];
      external += g.external_force.dot(g.velocity) + g.external_torque.dot(g.angular_velocity);
    });
  reduce_step(external);
  const double ext = power_;
  // The energy check is taken at the start of this step (synchronized_energy), so it is
  // compared with the external work up to there, not including this step's.
  work_at_step_start_ = work_external_;
  work_external_ += ext * dt_;
  if (checking) {
    double in_play = 0;
    for_grains(sys_, domain_, [&](int i) {
      const Grain& g = sys_.grains[i];
      in_play += std::fabs(g.mass * sys_.gravity.dot(saved_[i].position - start_position_[i])) + g.kinetic_energy();
    });
    if (domain_) domain_->reduce_sum(&in_play, 1);
    budget_ = std::max({budget_, in_play + stats_.elastic_energy, std::fabs(energy0_), std::fabs(work_external_)});
  }
  max_overlap_ = std::max(max_overlap_, stats_.max_overlap);
  node_checks_ += stats_.node_checks;
  check_state(budget_);
  if (engine_.step_count % settings_.observable_interval == 0) record_observables();
  // Frames on the output grid, and the end state unless a frame was just written.
  const bool final_frame =
      engine_.step_count == total && engine_.time - rec_.frame_time.back() > 0.25 * time_.output_interval;
  if (engine_.time >= next_frame_ * time_.output_interval - 0.5 * dt_ || final_frame) {
    record_frame();
    ++next_frame_;
  }
}

bool Runner::checkpoint_due() const {
  bool due = settings_.checkpoint_interval > 0 && since_checkpoint_.seconds() >= 60.0 * settings_.checkpoint_interval;
  // Decomposed, rank 0's clock decides for all: it restarts when rank 0 has written the file,
  // whereas the others' restart when their share of the gathers is done, and a checkpoint that
  // takes longer to write than the interval would then be due again at once.
  if (domain_ && settings_.checkpoint_interval > 0) due = domain_->any(domain_->root() && due);
  return due;
}

void Runner::save_checkpoint_now(const std::string& path, const std::string& config_text) {
  save_checkpoint(path, config_text);
  since_checkpoint_.restart();
}

RunSummary Runner::finish() {
  if (domain_) domain_->gather_all(sys_);
  RunSummary sum;
  sum.time_step = dt_;
  sum.critical_step = critical_;
  sum.steps = engine_.step_count;
  sum.simulated = engine_.time;
  sum.frames = static_cast<int>(rec_.frames.size());
  sum.wall_seconds = wall_.seconds();
  sum.node_checks = node_checks_;
  sum.max_overlap = max_overlap_;
  return sum;
}

RunSummary Runner::run(const std::string& checkpoint, const std::string& config_text) {
  start();
  Progress progress("simulate", total_steps() - engine_.step_count, "steps");
  while (!done()) {
    advance();
    // Decomposed, the interrupt is taken in reduce_step on every rank at once, not here.
    if (domain_) progress.count();
    else progress.advance();
    if (checkpoint_due()) save_checkpoint_now(checkpoint, config_text);
  }
  progress.finish();
  return finish();
}

void Runner::write(const std::string& path, const h5::FileInfo& info, const RunMetadata& meta) const {
  io::H5mdWriter w(path, info, sys_.grains.size());
  write_into(w, meta);
  w.commit();
}

void Runner::write_into(io::H5mdWriter& w, const RunMetadata& meta) const {
  for (size_t f = 0; f < rec_.frames.size(); ++f) w.write_frame(rec_.frame_step[f], rec_.frame_time[f], rec_.frames[f]);
  auto& root = w.file().root();
  h5::Group obs = root.require_group("observables");
  for (size_t k = 0; k < rec_.observable_names.size(); ++k) {
    h5::Group g = obs.create_group(rec_.observable_names[k]);
    g.write("step", rec_.observable_step);
    g.write("time", rec_.observable_time, {"s"});
    g.write("value", rec_.observable_values[k], {rec_.observable_units[k]});
  }
  obs.set_attr("description",
               "kinetic_energy_x/y/z: mean over grains of m v_x^2/2 (and y, z); kinetic_energy_rotational: mean of "
               "L.omega/2; max_overlap: deepest contact node; contact_nodes, contact_pairs: counts; elastic_energy: total");
  h5::Group p = root.require_group("parameters");
  p.set_attr("time_step", dt_);
  p.set_attr("critical_time_step", critical_);
  p.set_attr("grains", static_cast<long>(sys_.grains.size()));
  p.set_attr("condition", meta.condition);
  p.set_attr("morphology", static_cast<long>(meta.morphology));
  p.set_attr("mean_sphericity", meta.mean_sphericity);
  p.set_attr("mean_sphericity_wadell", meta.mean_sphericity_wadell);
  p.set_attr("mean_roundness", meta.mean_roundness);
  p.set_attr("source", meta.source);
  if (!meta.overrides.empty()) p.write_strings("overrides", meta.overrides);
  p.set_attr("friction", sys_.material.friction);
  p.set_attr("density", sys_.material.density);
  p.set_attr("normal_stiffness", sys_.material.normal_stiffness);
  p.set_attr("shear_stiffness", sys_.material.shear_stiffness);
  p.set_attr("global_damping", sys_.material.global_damping);
  p.set_attr("rotational_damping", sys_.material.rotation_damping());
  p.set_attr("contact_law", contact_laws().name(sys_.material.law));
  if (sys_.material.law == ContactLaw::kTraction) {
    p.set_attr("normal_stiffness_per_area", sys_.material.normal_stiffness_per_area);
    p.set_attr("shear_stiffness_per_area", sys_.material.shear_stiffness_per_area);
  }
  p.set_attr("gravity", std::vector<double>{sys_.gravity.x(), sys_.gravity.y(), sys_.gravity.z()});
  std::vector<long> shapes;
  std::vector<double> mass, diameter;
  double dsum = 0;
  for (const auto& g : sys_.grains) {
    shapes.push_back(g.shape);
    mass.push_back(g.mass);
    diameter.push_back(sys_.shapes[g.shape].equivalent_diameter);
    dsum += diameter.back();
  }
  p.set_attr("mean_diameter", sys_.grains.empty() ? 0.0 : dsum / sys_.grains.size());
  p.write("grain_shape", shapes);
  p.write("grain_mass", mass, {"kg"});
  p.write("grain_diameter", diameter, {"m"});
  std::vector<std::array<double, 3>> wp, wn;
  std::vector<double> wr, wf;
  std::vector<std::string> names;
  for (const auto& wall : sys_.walls) {
    wp.push_back({wall.point.x(), wall.point.y(), wall.point.z()});
    wn.push_back({wall.normal.x(), wall.normal.y(), wall.normal.z()});
    wr.push_back(wall.release_time);
    wf.push_back(wall.coulomb(sys_.material));
    names.push_back(wall.name);
  }
  p.write("wall_point", wp, {"m"});
  p.write("wall_normal", wn, {"1"});
  p.write("wall_release_time", wr, {"s"});
  p.write("wall_friction", wf, {"1"});
  if (!names.empty()) p.write_strings("wall_name", names);
}

// ------------------------------------------------------------------------------ checkpoints

namespace {
constexpr const char* kCheckpointSchema = "idem/checkpoint";
}

void Runner::save_checkpoint(const std::string& path, const std::string& config_text) const {
  // Decomposed: rank 0 gathers every grain's state and every shear history and writes the file
  // (the same file a serial run writes at that step; restore() reads it on every rank).
  std::vector<PairHistory> gathered;
  const std::vector<PairHistory>* histories = &const_cast<Engine&>(engine_).history();
  if (domain_) {
    domain_->gather_to_root(sys_);
    gathered = *histories;
    domain_->gather_histories(gathered);
    histories = &gathered;
    if (!domain_->root()) {
      if (part_) part_->save(nullptr);  // its gathers, matching rank 0's call below
      return;
    }
  }
  h5::File f = h5::File::create(path);
  f.write_info({kCheckpointSchema, "1.0", "simulate", config_text, ""});
  auto& r = f.root();
  r.set_attr("step", static_cast<long>(engine_.step_count));
  r.set_attr("time", engine_.time);
  r.set_attr("time_step", dt_);
  r.set_attr("next_frame", static_cast<long>(next_frame_));
  r.set_attr("work_external", work_external_);
  r.set_attr("energy0", energy0_);
  r.set_attr("energy_budget", budget_);
  r.set_attr("max_overlap", max_overlap_);
  const size_t n = sys_.grains.size();
  std::vector<std::array<double, 3>> x(n), v(n), l(n), x0(n);
  std::vector<std::array<double, 4>> q(n);
  for (size_t i = 0; i < n; ++i) {
    const Grain& g = sys_.grains[i];
    x[i] = {g.position.x(), g.position.y(), g.position.z()};
    v[i] = {g.velocity.x(), g.velocity.y(), g.velocity.z()};
    l[i] = {g.body_momentum.x(), g.body_momentum.y(), g.body_momentum.z()};
    q[i] = {g.orientation.w(), g.orientation.x(), g.orientation.y(), g.orientation.z()};
    x0[i] = {start_position_[i].x(), start_position_[i].y(), start_position_[i].z()};
  }
  r.write("state/position", x);
  r.write("state/velocity", v);
  r.write("state/body_momentum", l);
  r.write("state/orientation", q);
  r.write("state/start_position", x0);
  std::vector<long> active;
  for (const auto& w : sys_.walls) active.push_back(w.active);
  r.write("state/wall_active", active);
  // Shear histories, flattened.
  std::vector<std::uint64_t> keys;
  std::vector<std::int64_t> offsets{0};
  std::vector<std::uint32_t> nodes;
  std::vector<std::array<double, 3>> forces;
  for (const auto& h : *histories) {
    keys.push_back(h.key);
    for (const auto& e : h.entries) {
      nodes.push_back(e.node);
      forces.push_back({e.force[0], e.force[1], e.force[2]});
    }
    offsets.push_back(static_cast<std::int64_t>(nodes.size()));
  }
  r.write("history/key", keys);
  r.write("history/offset", offsets);
  r.write("history/node", nodes);
  r.write("history/force", forces);
  // The recording so far.
  const size_t frames = rec_.frames.size();
  std::vector<double> fx, fq, fv, fw;
  for (const auto& fr : rec_.frames) {
    for (auto& a : fr.position) fx.insert(fx.end(), a.begin(), a.end());
    for (auto& a : fr.orientation) fq.insert(fq.end(), a.begin(), a.end());
    for (auto& a : fr.velocity) fv.insert(fv.end(), a.begin(), a.end());
    for (auto& a : fr.angular_velocity) fw.insert(fw.end(), a.begin(), a.end());
  }
  r.write("recording/frame_step", rec_.frame_step);
  r.write("recording/frame_time", rec_.frame_time);
  r.write("recording/position", fx.data(), {frames, n, 3});
  r.write("recording/orientation", fq.data(), {frames, n, 4});
  r.write("recording/velocity", fv.data(), {frames, n, 3});
  r.write("recording/angular_velocity", fw.data(), {frames, n, 3});
  r.write("recording/observable_step", rec_.observable_step);
  r.write("recording/observable_time", rec_.observable_time);
  for (size_t k = 0; k < rec_.observable_names.size(); ++k)
    r.write("recording/observable_" + rec_.observable_names[k], rec_.observable_values[k]);
  if (part_) {
    const h5::Group coupled = r.require_group("coupled");
    part_->save(&coupled);
  }
  f.commit();
  log::info("checkpoint at step ", engine_.step_count, " (t = ", engine_.time, " s): ", path);
}

void Runner::restore(const std::string& path, const std::string& config_text) {
  h5::File f = h5::File::open(path, kCheckpointSchema, 1);
  const auto& r = f.root();
  if (f.read_info().config != config_text)
    throw SchemaError(cat(path, ": this checkpoint was written with other settings; restart with the same "
                                "configuration and input (compare its 'config' attribute with --print-config)"));
  const size_t n = sys_.grains.size();
  auto x = r.read_rows<double, 3>("state/position");
  if (x.size() != n) throw SchemaError(cat(path, ": holds ", x.size(), " grains, the scene has ", n));
  auto v = r.read_rows<double, 3>("state/velocity");
  auto l = r.read_rows<double, 3>("state/body_momentum");
  auto q = r.read_rows<double, 4>("state/orientation");
  auto x0 = r.read_rows<double, 3>("state/start_position");
  auto active = r.read<long>("state/wall_active");
  if (active.size() != sys_.walls.size()) throw SchemaError(cat(path, ": wall count differs from the scene"));
  for (size_t i = 0; i < n; ++i) {
    Grain& g = sys_.grains[i];
    g.position = {x[i][0], x[i][1], x[i][2]};
    g.velocity = {v[i][0], v[i][1], v[i][2]};
    g.body_momentum = {l[i][0], l[i][1], l[i][2]};
    g.orientation = Eigen::Quaterniond(q[i][0], q[i][1], q[i][2], q[i][3]);
    start_position_[i] = {x0[i][0], x0[i][1], x0[i][2]};
    g.update_derived();
  }
  for (size_t w = 0; w < sys_.walls.size(); ++w) sys_.walls[w].active = active[w] != 0;
  engine_.step_count = static_cast<std::int64_t>(r.attr_double("step"));
  engine_.time = r.attr_double("time");
  if (r.attr_double("time_step") != dt_)
    throw SchemaError(cat(path, ": time step ", r.attr_double("time_step"), " s differs from this run's ", dt_, " s"));
  next_frame_ = static_cast<std::int64_t>(r.attr_double("next_frame"));
  work_external_ = r.attr_double("work_external");
  energy0_ = r.attr_double("energy0");
  budget_ = r.attr_double("energy_budget");
  max_overlap_ = r.attr_double("max_overlap");
  auto keys = r.read<std::uint64_t>("history/key");
  auto offsets = r.read<std::int64_t>("history/offset");
  auto nodes = r.read<std::uint32_t>("history/node");
  auto forces = r.read_rows<double, 3>("history/force");
  auto& hist = engine_.history();
  hist.clear();
  for (size_t k = 0; k < keys.size(); ++k) {
    PairHistory h;
    h.key = keys[k];
    for (auto e = offsets[k]; e < offsets[k + 1]; ++e)
      h.entries.push_back({nodes[e], {forces[e][0], forces[e][1], forces[e][2]}});
    hist.push_back(std::move(h));
  }
  rec_.frame_step = r.read<std::int64_t>("recording/frame_step");
  rec_.frame_time = r.read<double>("recording/frame_time");
  auto px = r.read<double>("recording/position"), pq = r.read<double>("recording/orientation");
  auto pv = r.read<double>("recording/velocity"), pw = r.read<double>("recording/angular_velocity");
  rec_.frames.assign(rec_.frame_step.size(), {});
  for (size_t fr = 0; fr < rec_.frames.size(); ++fr) {
    auto& F = rec_.frames[fr];
    for (size_t i = 0; i < n; ++i) {
      const size_t b3 = (fr * n + i) * 3, b4 = (fr * n + i) * 4;
      F.position.push_back({px[b3], px[b3 + 1], px[b3 + 2]});
      F.orientation.push_back({pq[b4], pq[b4 + 1], pq[b4 + 2], pq[b4 + 3]});
      F.velocity.push_back({pv[b3], pv[b3 + 1], pv[b3 + 2]});
      F.angular_velocity.push_back({pw[b3], pw[b3 + 1], pw[b3 + 2]});
    }
  }
  rec_.observable_step = r.read<std::int64_t>("recording/observable_step");
  rec_.observable_time = r.read<double>("recording/observable_time");
  for (size_t k = 0; k < rec_.observable_names.size(); ++k)
    rec_.observable_values[k] = r.read<double>("recording/observable_" + rec_.observable_names[k]);
  if (part_) {
    if (!r.has("coupled")) throw SchemaError(cat(path, ": a checkpoint of a dry run, not of this coupled one"));
    part_->restore(r.group("coupled"));
  } else if (r.has("coupled")) {
    throw SchemaError(cat(path, ": a checkpoint of a coupled (wet) run, not of this dry one"));
  }
  // The engine's forces, stats and derived state are recomputed in the next step; decomposed,
  // every rank read the whole state, and the blocks are cut afresh from it.
  if (domain_) set_domain(domain_);
  log::info("restarting from ", path, " at step ", engine_.step_count, " (t = ", engine_.time, " s)");
}

}  // namespace idem::dem
