// Contact forces against independent computations.
#include <gtest/gtest.h>

#include "analytic_shapes.hpp"
#include "idem/dem/engine.hpp"

using namespace idem;

namespace {
dem::System two_spheres(double R, double overlap, int nodes) {
  dem::System sys;
  sys.shapes.push_back(test::sphere(R, nodes));
  sys.gravity.setZero();
  dem::Grain a, b;
  a.position = Eigen::Vector3d(0, 0, 0);
  b.position = Eigen::Vector3d(2 * R - overlap, 0.1 * R, -0.05 * R);  // off-axis: many nodes engage
  b.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  sys.grains = {a, b};
  sys.assign_mass_properties();
  return sys;
}
}  // namespace

TEST(Contact, SphereSphereForceEqualsTheNodeByNodeSum) {
  // Brute force over every node (no culling) with the same interpolation must agree to
  // round-off: culling may skip work, never a contact node.
  const double R = 0.425e-3;
  dem::System sys = two_spheres(R, 0.3 * R, 400);
  dem::Engine engine(sys);
  engine.compute_forces(1e-6);
  Eigen::Vector3d expected = Eigen::Vector3d::Zero();
  int contacts = 0;
  const dem::Shape& s = sys.shapes[0];
  for (int dir = 0; dir < 2; ++dir) {
    const dem::Grain& A = sys.grains[dir];
    const dem::Grain& B = sys.grains[1 - dir];
    for (const auto& node : s.nodes) {
      const Eigen::Vector3d p = A.position + A.rotation * node;
      const Eigen::Vector3d pb = B.rotation.transpose() * (p - B.position);
      Eigen::Vector3d g;
      const double phi = s.phi.value_and_gradient(pb, g);
      if (phi >= 0 || !s.phi.contains(pb)) continue;
      const Eigen::Vector3d f = -sys.material.normal_stiffness * phi * (B.rotation * g.normalized());
      expected += dir == 0 ? f : Eigen::Vector3d(-f);
      ++contacts;
    }
  }
  ASSERT_GT(contacts, 10);
  EXPECT_EQ(engine.stats().contact_nodes, contacts);
  EXPECT_LT((engine.forces()[0] - expected).norm(), 1e-12 * expected.norm());
  // Action and reaction (eqs. 7, 13).
  EXPECT_LT((engine.forces()[0] + engine.forces()[1]).norm(), 1e-12 * expected.norm());
}

TEST(Contact, SphereSphereForceMatchesTheAnalyticGeometry) {
  // With the exact distance |x - c_b| - R and the exact normal, the node sum differs from the
  // grid's only by trilinear interpolation of |x|: at most 3h²/(8R) per node in φ and h/R in
  // the normal direction. The bound below sums those per-node errors.
  const double R = 0.425e-3, h = R / 10;
  dem::System sys = two_spheres(R, 0.3 * R, 400);
  dem::Engine engine(sys);
  engine.compute_forces(1e-6);
  const double kn = sys.material.normal_stiffness;
  Eigen::Vector3d exact = Eigen::Vector3d::Zero();
  double bound = 0;
  for (int dir = 0; dir < 2; ++dir) {
    const dem::Grain& A = sys.grains[dir];
    const dem::Grain& B = sys.grains[1 - dir];
    for (const auto& node : sys.shapes[0].nodes) {
      const Eigen::Vector3d p = A.position + A.rotation * node;
      const double phi = (p - B.position).norm() - R;
      if (phi >= 3 * h * h / (8 * R)) continue;
      const Eigen::Vector3d f = phi < 0 ? Eigen::Vector3d(-kn * phi * (p - B.position).normalized()) : Eigen::Vector3d::Zero();
      exact += dir == 0 ? f : Eigen::Vector3d(-f);
      bound += kn * (3 * h * h / (8 * R) + std::max(-phi, 0.0) * h / R);
    }
  }
  EXPECT_LT((engine.forces()[0] - exact).norm(), bound);
  EXPECT_LT(bound, 0.2 * exact.norm());  // the check is meaningful
}

TEST(Contact, WallContactIsTheSumOverNodesBelowThePlane) {
  const double R = 0.425e-3;
  dem::System sys;
  sys.shapes.push_back(test::sphere(R, 300));
  sys.gravity.setZero();
  dem::Grain g;
  g.position = Eigen::Vector3d(0, 0, R - 0.05 * R);
  sys.grains = {g};
  sys.walls.push_back(dem::Wall{"floor", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()});
  sys.assign_mass_properties();
  dem::Engine engine(sys);
  engine.compute_forces(1e-6);
  double expected = 0;
  for (const auto& n : sys.shapes[0].nodes) expected += std::max(0.0, -(g.position.z() + n.z())) * sys.material.normal_stiffness;
  EXPECT_NEAR(engine.forces()[0].z(), expected, 1e-12 * expected);
  EXPECT_NEAR(engine.forces()[0].head<2>().norm(), 0.0, 1e-12 * expected);
}

TEST(Contact, TractionLawGivesPiRkh2ForASphereOnAPlane) {
  // The continuum answer: F = π R k h² for overlap h with stiffness per area k. Nodes carry equal
  // shares of the sphere's area (4πR²/N); with N = 20000 nodes the cap of depth h = 0.05R holds
  // about 500 of them, so the sampling error of the sum is about 1/sqrt(500) ≈ 4 % at worst and
  // far less for a Fibonacci lattice; 2 % is asserted.
  const double R = 0.425e-3, h = 0.05 * R;
  dem::System sys;
  dem::Shape s = test::sphere(R, 20000);
  s.node_area.assign(s.nodes.size(), 4 * M_PI * R * R / s.nodes.size());
  s.finalize();
  sys.shapes.push_back(s);
  sys.gravity.setZero();
  sys.material.law = dem::ContactLaw::kTraction;
  sys.material.normal_stiffness_per_area = 1e10;
  sys.material.shear_stiffness_per_area = 4e9;
  dem::Grain g;
  g.position = Eigen::Vector3d(0, 0, R - h);
  sys.grains = {g};
  sys.walls.push_back(dem::Wall{"floor", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()});
  sys.assign_mass_properties();
  dem::Engine engine(sys);
  engine.compute_forces(1e-6);
  const double analytic = M_PI * R * sys.material.normal_stiffness_per_area * h * h;
  EXPECT_NEAR(engine.forces()[0].z() / analytic, 1.0, 0.02);
}

TEST(Contact, AnalyticSpherePathIsOneLinearSpringAtTheClosestApproach) {
  // The opt-in analytic path (simulate.analytic_spheres) for shapes that are exact spheres: one
  // contact, F = k_n·δ along the line of centres. It is closed-form, so only rounding remains
  // (1e-12 relative).
  const double R = 0.425e-3, delta = 0.01 * R;
  dem::System sys;
  sys.shapes.push_back(test::sphere(R, 400));
  sys.gravity.setZero();
  sys.material.normal_stiffness = 2000;
  dem::Grain a, b;
  a.position = Eigen::Vector3d(0, 0, 0);
  b.position = Eigen::Vector3d(2 * R - delta, 0, 0);
  sys.grains = {a, b};
  sys.assign_mass_properties();
  dem::Engine engine(sys);
  engine.contact_model().analytic_spheres = true;
  engine.compute_forces(1e-6);
  EXPECT_NEAR(engine.forces()[0].x() / (-2000 * delta), 1.0, 1e-12);
  EXPECT_NEAR(engine.forces()[1].x() / (2000 * delta), 1.0, 1e-12);
  EXPECT_EQ(engine.forces()[0].y(), 0.0);
  EXPECT_LT(engine.torques()[0].norm(), 1e-18);
}

TEST(Contact, AnalyticSphereOnAWallIsOneLinearSpring) {
  // Sphere-plane on the analytic path: F = k_n·δ along the wall normal, no torque (closed form).
  const double R = 0.425e-3, delta = 0.02 * R;
  dem::System sys;
  sys.shapes.push_back(test::sphere(R, 400));
  sys.gravity.setZero();
  sys.material.normal_stiffness = 2000;
  dem::Grain g;
  g.position = Eigen::Vector3d(0, 0, R - delta);
  sys.grains = {g};
  sys.walls.push_back(dem::Wall{"floor", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()});
  sys.assign_mass_properties();
  dem::Engine engine(sys);
  engine.contact_model().analytic_spheres = true;
  engine.compute_forces(1e-6);
  EXPECT_NEAR(engine.forces()[0].z() / (2000 * delta), 1.0, 1e-12);
  EXPECT_LT(engine.torques()[0].norm(), 1e-18);
  EXPECT_EQ(engine.stats().contact_nodes, 1);
}
