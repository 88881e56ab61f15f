#include "idem/dem/engine.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "idem/dem/domain.hpp"

namespace idem::dem {

void System::assign_mass_properties() {
  for (auto& g : grains) {
    const Shape& s = shapes.at(g.shape);
    g.mass = material.density * s.volume;
    g.inertia = material.density * s.inertia_per_density;
    g.update_derived();
  }
}

const config::Choices<ContactLaw>& contact_laws() {
  static const config::Choices<ContactLaw> table{
      {ContactLaw::kPerNode, "per_node", "the paper's k_n per node"},
      {ContactLaw::kTraction, "traction", "stiffness per area x node area"},
  };
  return table;
}

const config::OptionTable<Material>& Material::options() {
  using config::Range;
  using M = Material;
  static const config::OptionTable<M> table{
      {
          {"density", &M::density, {"kg/m^3", Range::positive(), "grain density"}},
          {"friction", &M::friction, {"", Range::non_negative(), "Coulomb friction coefficient"}},
          {"normal_stiffness", &M::normal_stiffness, {"N/m", Range::positive(), "k_n per contact node"}},
          {"shear_stiffness", &M::shear_stiffness, {"N/m", Range::non_negative(), "k_s per contact node"}},
          {"global_damping", &M::global_damping, {"1/s", Range::non_negative(), "global damping gamma"}},
          {"rotational_damping", &M::rotational_damping,
           {"1/s", Range::non_negative().or_value(-1), "global damping of the rotation; -1: global_damping"}},
          config::choice("contact_law", &M::law, contact_laws(), {"", {}, "how a contact node's stiffness is set"}),
          {"normal_stiffness_per_area", &M::normal_stiffness_per_area,
           {"N/m^3", Range::non_negative(), "traction law: k_n per unit node area"}},
          {"shear_stiffness_per_area", &M::shear_stiffness_per_area,
           {"N/m^3", Range::non_negative(), "traction law: k_s per unit node area"}},
      },
      {
          {"normal_stiffness_per_area", [](const M& m) -> std::string {
             if (m.law != ContactLaw::kTraction || m.normal_stiffness_per_area > 0) return "";
             return "the traction law needs a positive stiffness per area";
           }},
      }};
  return table;
}

void Material::check() const { options().check(*this, "material"); }

Engine::Engine(System& system) : sys_(system) { sys_.material.check(); }

void Engine::set_domain(Domain* domain) {
  domain_ = domain;
  reference_.clear();  // the next step rebuilds the lists (and exchanges)
  epoch_.clear();
}

const std::vector<int>& Engine::owned() const { return domain_ ? domain_->owned() : all_; }
const std::vector<int>& Engine::local() const { return domain_ ? domain_->local() : all_; }

void Engine::build_candidates() {
  candidates_.clear();
  const int n = static_cast<int>(sys_.grains.size());
  double rmax = 0;
  for (const auto& g : sys_.grains) rmax = std::max(rmax, sys_.shapes[g.shape].bounding_radius());
  skin_ = grain_skin * rmax;
  node_skin_ = node_skin * rmax;
  // Decomposed: migration and the ghosts within reach of a candidate pair (centres closer
  // than two bounding radii and the skin) before the lists are made.
  if (domain_) {
    work_.resize(n, 0.0);
    domain_->exchange(sys_, history_, 2.0 * rmax + skin_, &work_);
    std::fill(work_.begin(), work_.end(), 0.0);
  }
  const std::vector<int>& local = this->local();
  auto owned = [&](int i) { return !domain_ || domain_->is_owned(i); };
  reference_.resize(n);
  reference_orientation_.resize(n);
  for (int i : local) {
    reference_[i] = sys_.grains[i].position;
    reference_orientation_[i] = sys_.grains[i].orientation;
  }
  if (n > 1 && rmax > 0) {
    // Sorted cell keys: no dense grid, so a grain flying far away costs nothing.
    const double cell = 2.0 * rmax + skin_;
    struct Item {
      std::int64_t cx, cy, cz;
      int grain;
    };
    auto less = [](const Item& a, const Item& b) {
      if (a.cx != b.cx) return a.cx < b.cx;
      if (a.cy != b.cy) return a.cy < b.cy;
      if (a.cz != b.cz) return a.cz < b.cz;
      return a.grain < b.grain;
    };
    std::vector<Item> items(local.size());
    for (size_t k = 0; k < local.size(); ++k) {
      const int i = local[k];
      const auto& p = sys_.grains[i].position;
      items[k] = {static_cast<std::int64_t>(std::floor(p.x() / cell)), static_cast<std::int64_t>(std::floor(p.y() / cell)),
                  static_cast<std::int64_t>(std::floor(p.z() / cell)), i};
    }
    std::vector<Item> sorted = items;
    std::sort(sorted.begin(), sorted.end(), less);
    for (size_t k = 0; k < local.size(); ++k) {
      const int i = local[k];
      const Item& me = items[k];
      const Grain& a = sys_.grains[i];
      const double ra = sys_.shapes[a.shape].bounding_radius();
      for (std::int64_t dx = -1; dx <= 1; ++dx)
        for (std::int64_t dy = -1; dy <= 1; ++dy)
          for (std::int64_t dz = -1; dz <= 1; ++dz) {
            const Item lo{me.cx + dx, me.cy + dy, me.cz + dz, -1};
            auto it = std::lower_bound(sorted.begin(), sorted.end(), lo, less);
            for (; it != sorted.end() && it->cx == lo.cx && it->cy == lo.cy && it->cz == lo.cz; ++it) {
              const int j = it->grain;
              if (j <= i) continue;
              if (!owned(i) && !owned(j)) continue;  // two ghosts: their owners' pair
              const Grain& b = sys_.grains[j];
              if (a.fixed && b.fixed) continue;
              const double rr = ra + sys_.shapes[b.shape].bounding_radius() + skin_;
              if ((a.position - b.position).squaredNorm() < rr * rr) candidates_.push_back({i, j});
            }
          }
    }
  }
  for (int i : this->owned()) {
    const Grain& g = sys_.grains[i];
    if (g.fixed) continue;
    const double r = sys_.shapes[g.shape].bounding_radius() + skin_;
    for (int w = 0; w < static_cast<int>(sys_.walls.size()); ++w) {
      const Wall& wall = sys_.walls[w];
      if ((g.position - wall.point).dot(wall.normal) < r) candidates_.push_back({i, -(w + 1)});
    }
  }
  std::sort(candidates_.begin(), candidates_.end(), [](const Pair& x, const Pair& y) { return x.key() < y.key(); });
  candidate_nodes_.assign(candidates_.size(), {});  // made on first use (epoch -1)
  analytic_built_ = model_.analytic_spheres;
  candidate_analytic_.resize(candidates_.size());
  needs_epoch_.assign(n, 0);
  for (size_t k = 0; k < candidates_.size(); ++k) {
    const Pair& p = candidates_[k];
    candidate_analytic_[k] = model_.is_analytic(sys_, p);
    if (!candidate_analytic_[k]) {
      needs_epoch_[p.a] = 1;
      if (p.b >= 0) needs_epoch_[p.b] = 1;
    }
  }
}

double Engine::moved_since(size_t i, const Eigen::Vector3d& x, const Eigen::Quaterniond& q) const {
  const Grain& g = sys_.grains[i];
  // Rotation angle θ from s = sin(θ/2) = |vec(q⁻¹ g.q)|, bounded from above without a libm call
  // where it is small (asin s ≤ s (1 + s²/5) for s ≤ 1/2): an over-estimate only refreshes a
  // list early.
  const double s = (q.conjugate() * g.orientation).vec().norm();
  const double theta = s <= 0.5 ? 2.0 * s * (1.0 + 0.2 * s * s) : 2.0 * std::asin(std::min(s, 1.0));
  return (g.position - x).norm() + theta * sys_.shapes[g.shape].bounding_radius();
}

void Engine::broad_phase() {
  const size_t n = sys_.grains.size();
  if (all_.size() != n) {
    all_.resize(n);
    std::iota(all_.begin(), all_.end(), 0);
  }
  bool rebuild = reference_.size() != n || analytic_built_ != model_.analytic_spheres;
  if (!rebuild)
    for (int i : owned())
      if (moved_since(i, reference_[i], reference_orientation_[i]) > 0.5 * skin_) {
        rebuild = true;
        break;
      }
  if (domain_) rebuild = domain_->any(rebuild);  // every rank rebuilds at the serial run's steps
  if (rebuild) build_candidates();
  // Epochs, then the node lists that are out of date.
  if (epoch_.size() != n) {
    epoch_.assign(n, 0);
    epoch_position_.resize(n);
    epoch_orientation_.resize(n);
    for (size_t i = 0; i < n; ++i) {
      epoch_position_[i] = sys_.grains[i].position;
      epoch_orientation_[i] = sys_.grains[i].orientation;
    }
  }
  for (int i : local())
    if (needs_epoch_[i] && moved_since(i, epoch_position_[i], epoch_orientation_[i]) > 0.25 * node_skin_) {
      ++epoch_[i];
      epoch_position_[i] = sys_.grains[i].position;
      epoch_orientation_[i] = sys_.grains[i].orientation;
    }
  stale_.clear();
  for (size_t k = 0; k < candidates_.size(); ++k) {
    const Pair& p = candidates_[k];
    const PairNodes& pn = candidate_nodes_[k];
    if (candidate_analytic_[k]) continue;  // no node lists: one closed-form contact
    if (pn.epoch_a != epoch_[p.a] || (p.b >= 0 && pn.epoch_b != epoch_[p.b])) stale_.push_back(k);
  }
  tbb::parallel_for(tbb::blocked_range<size_t>(0, stale_.size(), 8), [&](const auto& r) {
    for (size_t s = r.begin(); s < r.end(); ++s) {
      const size_t k = stale_[s];
      const Pair& p = candidates_[k];
      PairNodes pn = model_.near_nodes(sys_, p, node_skin_);
      pn.epoch_a = epoch_[p.a];
      pn.epoch_b = p.b >= 0 ? epoch_[p.b] : 0;
      candidate_nodes_[k] = std::move(pn);
    }
  });
  pairs_.clear();
  pair_nodes_.clear();
  for (size_t k = 0; k < candidates_.size(); ++k) {
    const Pair& p = candidates_[k];
    const Grain& a = sys_.grains[p.a];
    const double ra = sys_.shapes[a.shape].bounding_radius();
    if (candidate_analytic_[k]) {
      // Spheres: the pair is evaluated when the spheres (or the sphere and the plane) overlap.
      const double R = *sys_.shapes[a.shape].sphere_radius;
      bool touching;
      if (p.b >= 0) {
        const Grain& b = sys_.grains[p.b];
        const double rr = R + *sys_.shapes[b.shape].sphere_radius;
        touching = (a.position - b.position).squaredNorm() < rr * rr;
      } else {
        const Wall& w = sys_.walls[-p.b - 1];
        touching = w.active && !(w.release_time >= 0 && time >= w.release_time) &&
                   (a.position - w.point).dot(w.normal) < R;
      }
      if (touching) {
        pairs_.push_back(p);
        pair_nodes_.push_back(nullptr);
      }
      continue;
    }
    if (p.b >= 0) {
      if (candidate_nodes_[k].empty()) continue;
      const Grain& b = sys_.grains[p.b];
      const double rr = ra + sys_.shapes[b.shape].bounding_radius();
      if ((a.position - b.position).squaredNorm() < rr * rr) {
        pairs_.push_back(p);
        pair_nodes_.push_back(&candidate_nodes_[k]);
      }
    } else {
      const Wall& w = sys_.walls[-p.b - 1];
      if (!w.active || (w.release_time >= 0 && time >= w.release_time)) continue;
      if (!candidate_nodes_[k].empty()) {
        pairs_.push_back(p);
        pair_nodes_.push_back(&candidate_nodes_[k]);
      }
    }
  }
}

void Engine::compute_forces(double dt) {
  // The grains' derived state (rotation, angular velocity) is current: integrate() and the
  // setters keep it so.
  broad_phase();
  results_.resize(pairs_.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, pairs_.size(), 4), [&](const auto& range) {
    for (size_t k = range.begin(); k < range.end(); ++k) {
      const std::uint64_t key = pairs_[k].key();
      auto it = std::lower_bound(history_.begin(), history_.end(), key,
                                 [](const PairHistory& h, std::uint64_t v) { return h.key < v; });
      const PairHistory* prev = (it != history_.end() && it->key == key) ? &*it : nullptr;
      results_[k] = model_.evaluate(sys_, pairs_[k], dt, prev, pair_nodes_[k]);
    }
  });
  const size_t n = sys_.grains.size();
  force_.assign(n, Eigen::Vector3d::Zero());
  torque_.assign(n, Eigen::Vector3d::Zero());
  stats_ = ContactStats{};
  wall_power_ = 0;
  std::vector<PairHistory> next;
  next.reserve(results_.size());
  // Decomposed: forces on the owned grains only (a ghost's are summed by its owner, from the
  // same pairs in the same order), statistics on the rank owning the pair's first grain.
  auto owned = [&](int i) { return !domain_ || domain_->is_owned(i); };
  for (size_t k = 0; k < pairs_.size(); ++k) {
    PairResult& r = results_[k];
    const Pair& p = pairs_[k];
    const bool mine = owned(p.a);
    if (mine) {
      force_[p.a] += r.force_a;
      torque_[p.a] += r.torque_a;
    }
    if (p.b >= 0) {
      if (owned(p.b)) {
        force_[p.b] += r.force_b;
        torque_[p.b] += r.torque_b;
      }
    } else {
      wall_power_ += r.force_a.dot(sys_.walls[-p.b - 1].velocity);
    }
    if (r.contact_nodes) next.push_back(std::move(r.history));
    if (domain_) {  // the work of the pair, for the re-cut (domain.hpp)
      const double checks = static_cast<double>(r.node_checks);
      if (mine) work_[p.a] += p.b >= 0 ? 0.5 * checks : checks;
      if (p.b >= 0 && owned(p.b)) work_[p.b] += 0.5 * checks;
    }
    if (!mine) continue;
    stats_.node_checks += r.node_checks;
    if (r.contact_nodes) {
      stats_.contact_nodes += r.contact_nodes;
      ++stats_.contact_pairs;
      stats_.elastic_energy += r.elastic_energy;
      if (-r.min_phi > stats_.max_overlap) {
        stats_.max_overlap = -r.min_phi;
        stats_.max_overlap_grain = r.min_phi_grain;
        stats_.max_overlap_partner = r.min_phi_grain == p.a ? p.b : p.a;
      }
    }
  }
  history_.swap(next);
  if (domain_)
    for (int i : this->owned()) work_[i] += 1.0;
  for (int i : this->owned()) {
    const Grain& g = sys_.grains[i];
    force_[i] += g.mass * sys_.gravity + g.external_force;
    torque_[i] += g.external_torque;
  }
}

void Engine::step(double dt) {
  compute_forces(dt);
  const double gamma = sys_.material.global_damping, gamma_r = sys_.material.rotation_damping();
  const std::vector<int>& mine = owned();
  tbb::parallel_for(tbb::blocked_range<size_t>(0, mine.size(), 64), [&](const auto& r) {
    for (size_t k = r.begin(); k < r.end(); ++k) {
      const int i = mine[k];
      integrate(sys_.grains[i], force_[i], torque_[i], dt, gamma, gamma_r);
    }
  });
  if (domain_) domain_->update_ghosts(sys_);
  ++step_count;
  time += dt;
}

namespace {
// cos and sin of x; for the tiny angles of a DEM step (|x| < 1e-3) by their Taylor series, which
// there agree with libm to the last bit (the next terms are below 1e-25) at a fraction of the cost.
inline void cos_sin(double x, double& c, double& s) {
  if (std::fabs(x) < 1e-3) {
    const double x2 = x * x;
    s = x * (1.0 - x2 / 6.0 * (1.0 - x2 / 20.0));
    c = 1.0 - x2 / 2.0 * (1.0 - x2 / 12.0 * (1.0 - x2 / 30.0));
  } else {
    c = std::cos(x);
    s = std::sin(x);
  }
}

// Rotation about body axis `axis` for time tau of the sub-Hamiltonian L_axis²/(2 I_axis).
inline void rotate_about_body_axis(Grain& g, int axis, double tau) {
  const double theta = tau * g.body_momentum[axis] / g.inertia[axis];
  if (theta == 0) return;
  double c, s;
  cos_sin(0.5 * theta, c, s);
  Eigen::Quaterniond r(c, 0, 0, 0);
  r.vec()[axis] = s;
  g.orientation = g.orientation * r;
  // The body-frame momentum turns the other way: L_b ← Rot_axis(-θ) L_b (double-angle forms).
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  const double ct = 1.0 - 2.0 * s * s, st = 2.0 * s * c;
  const double li = g.body_momentum[i], lj = g.body_momentum[j];
  g.body_momentum[i] = ct * li + st * lj;
  g.body_momentum[j] = -st * li + ct * lj;
}
}  // namespace

void free_rotation(Grain& g, double dt) {
  if (g.inertia[0] == g.inertia[1] && g.inertia[1] == g.inertia[2]) {
    // A spherical top: ω is constant and the body-frame momentum with it; one exact rotation.
    const double l = g.body_momentum.norm();
    if (l == 0) return;
    double c, s;
    cos_sin(0.5 * dt * l / g.inertia[0], c, s);
    const Eigen::Vector3d v = (s / l) * g.body_momentum;
    g.orientation = g.orientation * Eigen::Quaterniond(c, v.x(), v.y(), v.z());
    g.orientation.normalize();
    return;
  }
  rotate_about_body_axis(g, 0, 0.5 * dt);
  rotate_about_body_axis(g, 1, 0.5 * dt);
  rotate_about_body_axis(g, 2, dt);
  rotate_about_body_axis(g, 1, 0.5 * dt);
  rotate_about_body_axis(g, 0, 0.5 * dt);
  g.orientation.normalize();
}

void integrate(Grain& g, const Eigen::Vector3d& force, const Eigen::Vector3d& torque, double dt, double gamma,
               double gamma_r) {
  if (g.fixed) {
    g.velocity.setZero();
    g.body_momentum.setZero();
    g.update_derived();
    return;
  }
  const double a = 1.0 - 0.5 * gamma * dt, b = 1.0 / (1.0 + 0.5 * gamma * dt);
  g.velocity = (a * g.velocity + (dt / g.mass) * force) * b;
  g.position += dt * g.velocity;
  const Eigen::Matrix3d& R = g.rotation;  // current: kept by update_derived()
  Eigen::Vector3d L = R * g.body_momentum;
  const double ar = 1.0 - 0.5 * gamma_r * dt, br = 1.0 / (1.0 + 0.5 * gamma_r * dt);
  L = (ar * L + dt * torque) * br;
  g.body_momentum = R.transpose() * L;
  free_rotation(g, dt);
  g.update_derived();
}

}  // namespace idem::dem
