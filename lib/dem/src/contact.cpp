#include "idem/dem/contact.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace idem::dem {

namespace {

constexpr std::uint32_t kSecondGrain = 0x80000000u;

// Per-node stiffness for the chosen law.
struct Stiffness {
  double kn, ks;
};
inline Stiffness node_stiffness(const Material& m, const Shape& s, int node) {
  if (m.law == ContactLaw::kTraction)
    return {m.normal_stiffness_per_area * s.node_area[node], m.shear_stiffness_per_area * s.node_area[node]};
  return {m.normal_stiffness, m.shear_stiffness};
}

// Walks the previous step's sorted entries alongside the nodes being evaluated.
class HistoryCursor {
 public:
  explicit HistoryCursor(const PairHistory* h)
      : it_(h ? h->entries.data() : nullptr), end_(h ? h->entries.data() + h->entries.size() : nullptr) {}
  // The remembered shear force for `key`, or zero.
  Eigen::Vector3d find(std::uint32_t key) {
    while (it_ != end_ && it_->node < key) ++it_;
    if (it_ != end_ && it_->node == key) return Eigen::Vector3d(it_->force[0], it_->force[1], it_->force[2]);
    return Eigen::Vector3d::Zero();
  }

 private:
  const ShearEntry* it_;
  const ShearEntry* end_;
};

// The shear force at a contact node after this step (eqs. 9-12): the old force rotated onto the
// current tangent plane (keeping its magnitude), incremented by -k_s·v_t·Δt, capped at μ|F_n|.
inline Eigen::Vector3d shear_force(Eigen::Vector3d fs, const Eigen::Vector3d& n, const Eigen::Vector3d& v_rel,
                                   double ks, double dt, double mu, double fn) {
  const double old = fs.norm();
  if (old > 0) {
    fs -= fs.dot(n) * n;
    const double now = fs.norm();
    fs = now > 1e-300 ? Eigen::Vector3d(fs * (old / now)) : Eigen::Vector3d::Zero();
  }
  const Eigen::Vector3d vt = v_rel - v_rel.dot(n) * n;
  fs -= ks * dt * vt;
  const double cap = mu * fn;
  const double mag = fs.norm();
  if (mag > cap) fs *= cap / mag;
  return fs;
}

// The analytic sphere paths' single contact: a linear spring k_n·δ along n (the normal into
// grain a), its tangential spring (history key 0) at relative velocity v_rel, capped by μ = mu.
// Sets r's history, contact count, overlap and elastic energy; returns the force on grain a.
Eigen::Vector3d single_spring(const Material& m, double mu, const Eigen::Vector3d& n, double overlap,
                              const Eigen::Vector3d& v_rel, double dt, HistoryCursor& cursor, int grain_a,
                              PairResult& r) {
  const Eigen::Vector3d f_n = m.normal_stiffness * overlap * n;
  const Eigen::Vector3d f_s = shear_force(cursor.find(0), n, v_rel, m.shear_stiffness, dt, mu, f_n.norm());
  r.history.entries.push_back({0, {f_s.x(), f_s.y(), f_s.z()}});
  r.contact_nodes = 1;
  r.min_phi = -overlap;
  r.min_phi_grain = grain_a;
  r.elastic_energy = 0.5 * m.normal_stiffness * overlap * overlap +
                     (m.shear_stiffness > 0 ? 0.5 * f_s.squaredNorm() / m.shear_stiffness : 0.0);
  return f_n + f_s;
}

// Contacts of A's nodes with B's level set; forces on A (and reactions on B when b_moves).
void nodes_in_level_set(const System& sys, int ia, int ib, std::uint32_t flag, double dt, HistoryCursor& cursor,
                        PairResult& r, Eigen::Vector3d& fa, Eigen::Vector3d& ta, Eigen::Vector3d& fb,
                        Eigen::Vector3d& tb, const std::vector<int>* list) {
  if (list && list->empty()) return;
  const Grain& A = sys.grains[ia];
  const Grain& B = sys.grains[ib];
  const Shape& sa = sys.shapes[A.shape];
  const Shape& sb = sys.shapes[B.shape];
  const Material& m = sys.material;
  const Eigen::Matrix3d& Ra = A.rotation;
  // One transform per node, A's body frame to B's: x_b = M x_a + t.
  const Eigen::Matrix3d M = B.rotation.transpose() * Ra;
  const Eigen::Vector3d t = B.rotation.transpose() * (A.position - B.position);
  // Only A's nodes within B's bounding sphere and B's grid box can be inside B: the box, turned
  // into A's frame, and the sphere give two boxes whose intersection bounds the search.
  const double rb = sb.bounding_radius();
  const levelset::Grid& grid = sb.phi;
  const Eigen::Vector3d lo = grid.lower(), hi = grid.upper();
  // Pass 1 locates the cells of the nodes that may be inside B and prefetches them; pass 2
  // interpolates. They alternate in batches that stay in L1, nodes in increasing order.
  struct Candidate {
    int node;
    levelset::Grid::Cell cell;
  };
  constexpr int kBatch = 64;
  Candidate batch[kBatch];
  int count = 0;
  auto interpolate_batch = [&] {
    for (int c = 0; c < count; ++c) {
      const Candidate& cand = batch[c];
      const int i = cand.node;
      Eigen::Vector3d grad;
      double phi;
      if (!grid.interpolate(cand.cell, phi, grad)) continue;
      const Eigen::Vector3d p = A.position + Ra * sa.nodes[i];
      const double gn = grad.norm();
      if (!(gn > 0)) continue;
      const Eigen::Vector3d n = B.rotation * (grad / gn);  // B's outward normal, lab
      const Stiffness k = node_stiffness(m, sa, i);
      const Eigen::Vector3d f_n = -k.kn * phi * n;         // pushes A out of B
      const Eigen::Vector3d arm_a = p - A.position, arm_b = p - B.position;
      const Eigen::Vector3d v_rel =
          A.velocity + A.angular_velocity.cross(arm_a) - B.velocity - B.angular_velocity.cross(arm_b);
      const std::uint32_t key = static_cast<std::uint32_t>(i) | flag;
      const Eigen::Vector3d f_s = shear_force(cursor.find(key), n, v_rel, k.ks, dt, m.friction, f_n.norm());
      r.history.entries.push_back({key, {f_s.x(), f_s.y(),
                                         f_s.z()}});
      const Eigen::Vector3d f = f_n + f_s;
      fa += f;
      ta += arm_a.cross(f);
      fb -= f;
      tb -= arm_b.cross(f);
      ++r.contact_nodes;
      r.elastic_energy += 0.5 * k.kn * phi * phi + (k.ks > 0 ? 0.5 * f_s.squaredNorm() / k.ks : 0.0);
      if (phi < r.min_phi) {
        r.min_phi = phi;
        r.min_phi_grain = ia;
      }
    }
    count = 0;
  };
  auto consider = [&](int i) {
    const Eigen::Vector3d pb = M * sa.nodes[i] + t;
    if (pb.squaredNorm() > rb * rb) return;
    if ((pb.array() < lo.array()).any() || (pb.array() > hi.array()).any()) return;
    ++r.node_checks;
    const levelset::Grid::Cell cell = grid.locate_and_prefetch(pb);
    if (cell.offset < 0) return;
    batch[count++] = {i, cell};
    if (count == kBatch) interpolate_batch();
  };
  if (list) {
    for (int i : *list) consider(i);
  } else {
    const Eigen::Matrix3d Mt = M.transpose();  // B's body frame to A's
    const Eigen::Vector3d centre_a = -(Mt * t);  // B's centre of mass in A's frame
    const Eigen::Vector3d box_centre = Mt * (0.5 * (lo + hi)) + centre_a;
    const Eigen::Vector3d box_half = Mt.cwiseAbs() * (0.5 * (hi - lo));
    const Eigen::Vector3d query_lo = (box_centre - box_half).cwiseMax(centre_a - Eigen::Vector3d::Constant(rb));
    const Eigen::Vector3d query_hi = (box_centre + box_half).cwiseMin(centre_a + Eigen::Vector3d::Constant(rb));
    sa.for_nodes_in_box(query_lo, query_hi, centre_a, rb, consider);
  }
  interpolate_batch();
}

}  // namespace

namespace {
// Nodes of A whose φ_B is below `skin` (lab state as it is now).
std::vector<int> nodes_within(const System& sys, int ia, int ib, double skin) {
  const Grain& A = sys.grains[ia];
  const Grain& B = sys.grains[ib];
  const Shape& sa = sys.shapes[A.shape];
  const Shape& sb = sys.shapes[B.shape];
  const Eigen::Matrix3d M = B.rotation.transpose() * A.rotation;
  const Eigen::Vector3d t = B.rotation.transpose() * (A.position - B.position);
  const Eigen::Matrix3d Mt = M.transpose();
  const Eigen::Vector3d centre_a = -(Mt * t);
  const double reach = sb.bounding_radius() + skin;
  const Eigen::Vector3d lo = sb.phi.lower() - Eigen::Vector3d::Constant(skin);
  const Eigen::Vector3d hi = sb.phi.upper() + Eigen::Vector3d::Constant(skin);
  const Eigen::Vector3d box_centre = Mt * (0.5 * (lo + hi)) + centre_a;
  const Eigen::Vector3d box_half = Mt.cwiseAbs() * (0.5 * (hi - lo));
  const Eigen::Vector3d query_lo = (box_centre - box_half).cwiseMax(centre_a - Eigen::Vector3d::Constant(reach));
  const Eigen::Vector3d query_hi = (box_centre + box_half).cwiseMin(centre_a + Eigen::Vector3d::Constant(reach));
  std::vector<int> out;
  sa.for_nodes_in_box(query_lo, query_hi, centre_a, reach, [&](int i) {
    const Eigen::Vector3d pb = M * sa.nodes[i] + t;
    if (pb.squaredNorm() > reach * reach) return;
    // Outside the box φ is at least the distance to it (Grid::value), so this is exact too.
    if (sb.phi.value(pb) < skin) out.push_back(i);
  });
  return out;
}
}  // namespace

bool ContactModel::is_analytic(const System& sys, const Pair& pair) const {
  if (!analytic_spheres || !sys.shapes[sys.grains[pair.a].shape].sphere_radius) return false;
  return pair.b < 0 || sys.shapes[sys.grains[pair.b].shape].sphere_radius.has_value();
}

PairNodes ContactModel::near_nodes(const System& sys, const Pair& pair, double skin) const {
  PairNodes n;
  if (pair.b < 0) {
    const Grain& A = sys.grains[pair.a];
    const Shape& sa = sys.shapes[A.shape];
    const Wall& w = sys.walls[-pair.b - 1];
    const double dist = (A.position - w.point).dot(w.normal) - skin;
    const Eigen::Vector3d nb = A.rotation.transpose() * w.normal;
    sa.for_nodes_below(nb, dist, [&](int i) {
      if (dist + sa.nodes[i].dot(nb) < 0) n.a_in_b.push_back(i);
    });
    return n;
  }
  n.a_in_b = nodes_within(sys, pair.a, pair.b, skin);
  n.b_in_a = nodes_within(sys, pair.b, pair.a, skin);
  return n;
}

PairResult ContactModel::evaluate(const System& sys, const Pair& pair, double dt, const PairHistory* previous,
                                  const PairNodes* nodes) const {
  PairResult r;
  r.history.key = pair.key();
  if (previous) r.history.entries.reserve(previous->entries.size() + 4);
  HistoryCursor cursor(previous);
  const Grain& A = sys.grains[pair.a];
  const Shape& sa = sys.shapes[A.shape];
  const Material& m = sys.material;
  if (pair.b < 0) {
    const Wall& w = sys.walls[-pair.b - 1];
    const double dist = (A.position - w.point).dot(w.normal);
    if (analytic_spheres && sa.sphere_radius) {
      // One contact where the sphere meets the plane, stiffness k_n per contact.
      const double R = *sa.sphere_radius, overlap = R - dist;
      if (overlap <= 0) return r;
      const Eigen::Vector3d ra = -(R - 0.5 * overlap) * w.normal;
      const Eigen::Vector3d v_rel = A.velocity + A.angular_velocity.cross(ra) - w.velocity;
      const Eigen::Vector3d f = single_spring(m, w.coulomb(m), w.normal, overlap, v_rel, dt, cursor, pair.a, r);
      r.force_a = f;
      r.torque_a = ra.cross(f);
      return r;
    }
    const Eigen::Vector3d nb = A.rotation.transpose() * w.normal;
    const double mu = w.coulomb(m);
    auto node = [&](int i) {
      const double phi = dist + sa.nodes[i].dot(nb);
      if (phi >= 0) return;
      ++r.node_checks;
      const Stiffness k = node_stiffness(m, sa, i);
      const Eigen::Vector3d f_n = -k.kn * phi * w.normal;
      const Eigen::Vector3d ra = A.rotation * sa.nodes[i];
      const Eigen::Vector3d v_rel = A.velocity + A.angular_velocity.cross(ra) - w.velocity;
      const std::uint32_t key = static_cast<std::uint32_t>(i);
      const Eigen::Vector3d f_s = shear_force(cursor.find(key), w.normal, v_rel, k.ks, dt, mu, f_n.norm());
      r.history.entries.push_back({key, {f_s.x(), f_s.y(),
                                         f_s.z()}});
      const Eigen::Vector3d f = f_n + f_s;
      r.force_a += f;
      r.torque_a += ra.cross(f);
      ++r.contact_nodes;
      r.elastic_energy += 0.5 * k.kn * phi * phi + (k.ks > 0 ? 0.5 * f_s.squaredNorm() / k.ks : 0.0);
      if (phi < r.min_phi) {
        r.min_phi = phi;
        r.min_phi_grain = pair.a;
      }
    };
    if (nodes) {
      for (int i : nodes->a_in_b) node(i);
    } else {
      sa.for_nodes_below(nb, dist, node);
    }
    return r;
  }
  const Grain& B = sys.grains[pair.b];
  const Shape& sb = sys.shapes[B.shape];
  if (analytic_spheres && sa.sphere_radius && sb.sphere_radius) {
    // One contact at the closest approach, stiffness k_n (per contact), as for DEM spheres.
    const Eigen::Vector3d d = B.position - A.position;
    const double dist = d.norm();
    const double overlap = *sa.sphere_radius + *sb.sphere_radius - dist;
    if (overlap <= 0 || dist <= 0) return r;
    const Eigen::Vector3d n = -d / dist;  // B's outward normal at the contact, towards A
    const Eigen::Vector3d p = A.position - n * (*sa.sphere_radius - 0.5 * overlap);
    const Eigen::Vector3d ra = p - A.position, rb = p - B.position;
    const Eigen::Vector3d v_rel = A.velocity + A.angular_velocity.cross(ra) - B.velocity - B.angular_velocity.cross(rb);
    const Eigen::Vector3d f = single_spring(m, m.friction, n, overlap, v_rel, dt, cursor, pair.a, r);
    r.force_a = f;
    r.torque_a = ra.cross(f);
    r.force_b = -f;
    r.torque_b = -rb.cross(f);
    return r;
  }
  nodes_in_level_set(sys, pair.a, pair.b, 0, dt, cursor, r, r.force_a, r.torque_a, r.force_b, r.torque_b,
                     nodes ? &nodes->a_in_b : nullptr);
  nodes_in_level_set(sys, pair.b, pair.a, kSecondGrain, dt, cursor, r, r.force_b, r.torque_b, r.force_a,
                     r.torque_a, nodes ? &nodes->b_in_a : nullptr);
  return r;
}

}  // namespace idem::dem
