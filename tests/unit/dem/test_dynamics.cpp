// Motion: resting, colliding, spinning and sliding against their analytic answers.
#include <gtest/gtest.h>

#include "analytic_shapes.hpp"
#include "idem/dem/engine.hpp"
#include "idem/dem/run.hpp"
#include "idem/core/error.hpp"
#include "idem/dem/timestep.hpp"

using namespace idem;

namespace {
constexpr double kR = 0.425e-3;  // the paper's grain radius (d = 0.85 mm)

Eigen::Vector3d momentum(const dem::System& s) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (const auto& g : s.grains) p += g.mass * g.velocity;
  return p;
}
double kinetic(const dem::System& s) {
  double e = 0;
  for (const auto& g : s.grains) e += g.kinetic_energy();
  return e;
}
}  // namespace

TEST(Dynamics, SphereOnAWallSettlesAtTheOverlapItsNodesPredict) {
  // The sphere rests on its pole node alone (the next node ring is 0.02R higher, far above the
  // overlap), so equilibrium is k_n·δ = m·g. Global damping 15 1/s (the paper's settling value)
  // damps the contact oscillation as exp(-γt/2): after 2 s the residual is e^-15 ≈ 3e-7 of δ.
  dem::System sys;
  sys.shapes.push_back(test::sphere(kR, 300));
  sys.material.global_damping = 15;
  dem::Grain g;
  g.position = Eigen::Vector3d(0, 0, kR);
  sys.grains = {g};
  sys.walls.push_back(dem::Wall{"floor", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()});
  sys.assign_mass_properties();
  const dem::DemSettings defaults;  // the automatic step simulate uses
  const double dt = dem::stable_time_step(sys, defaults.expected_contact_nodes, defaults.safety).chosen;
  dem::Engine engine(sys);
  while (engine.time < 2.0) engine.step(dt);
  const double delta = kR - sys.grains[0].position.z();
  const double predicted = sys.grains[0].mass * 9.81 / sys.material.normal_stiffness;
  EXPECT_NEAR(delta / predicted, 1.0, 1e-5);
  EXPECT_EQ(engine.stats().contact_nodes, 1);
  EXPECT_LT(sys.grains[0].velocity.norm(), 1e-3 * predicted / dt * 1e-3);
}

TEST(Dynamics, TractionLawSphereSettlesAtTheDiscreteEquilibrium) {
  // Equilibrium of the traction law over the actual nodes: Σ k A_i max(0, h - z_i) = m g, solved
  // by bisection at the final orientation; the simulated overlap must match it. (A sphere made
  // of nodes keeps rolling very slowly across the slightly uneven Fibonacci lattice, sinking
  // towards denser patches, so the state is quasi-static: the vertical force balance is asserted,
  // not zero velocity.)
  dem::System sys;
  dem::Shape s = test::sphere(kR, 4000);
  s.node_area.assign(s.nodes.size(), 4 * M_PI * kR * kR / s.nodes.size());
  s.finalize();
  sys.shapes.push_back(s);
  sys.material.law = dem::ContactLaw::kTraction;
  sys.material.normal_stiffness_per_area = 2e9;
  sys.material.shear_stiffness_per_area = 0.8e9;
  sys.material.global_damping = 400;  // strong damping: this test is about the static state
  dem::Grain g;
  g.position = Eigen::Vector3d(0, 0, kR);
  sys.grains = {g};
  sys.walls.push_back(dem::Wall{"floor", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()});
  sys.assign_mass_properties();
  dem::Engine engine(sys);
  const double dt = 2e-7;
  while (engine.time < 0.05) engine.step(dt);
  const dem::Grain& f = sys.grains[0];
  std::vector<double> z;
  for (const auto& n : sys.shapes[0].nodes) z.push_back((f.rotation * n).z() + kR);  // height above the lowest point of the ideal sphere
  const double weight = f.mass * 9.81, k = sys.material.normal_stiffness_per_area * sys.shapes[0].node_area[0];
  auto load = [&](double h) {
    double sum = 0;
    for (double zi : z) sum += k * std::max(0.0, h - zi);
    return sum;
  };
  double lo = 0, hi = kR;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (load(mid) < weight ? lo : hi) = mid;
  }
  const double predicted = lo;  // penetration of the ideal sphere's bottom below the wall
  const double simulated = kR - f.position.z();
  EXPECT_NEAR(simulated / predicted, 1.0, 1e-4);
  // Rolling at ~1e-4 m/s over a 0.4 mm radius needs accelerations ~1e-5 m/s², far below 1 % of g.
  EXPECT_LT(std::fabs(engine.forces()[0].z()), 0.01 * weight);
}

TEST(Dynamics, HeadOnCollisionConservesEnergyAndMomentum) {
  // Undamped, elastic: kinetic energy after separation equals that before within 0.5 % at a
  // quarter of the critical step; momentum is conserved to round-off because every node force
  // has its exact reaction. The energy error is leapfrog's contact-entry/exit error over the
  // sphere's 400 nodes: it depends on where the steps fall as nodes enter and leave, not only
  // on the step size (measured: 0.3-0.6 % for steps 0.275-0.6 of the critical one, 0.60 % at
  // the automatic step 0.5), so it is asserted at one resolved step; the automatic step's
  // default is set by the collapse's own convergence (timestep.hpp).
  dem::System sys;
  sys.shapes.push_back(test::sphere(kR, 400));
  sys.gravity.setZero();
  sys.material.global_damping = 0;
  dem::Grain a, b;
  a.position = Eigen::Vector3d(-1.2 * kR, 0, 0);
  b.position = Eigen::Vector3d(1.2 * kR, 0, 0);
  b.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, 1, 0.2).normalized()));
  a.velocity = Eigen::Vector3d(0.1, 0, 0);
  b.velocity = Eigen::Vector3d(-0.1, 0, 0);
  sys.grains = {a, b};
  sys.assign_mass_properties();
  const double e0 = kinetic(sys);
  const Eigen::Vector3d p0 = momentum(sys);
  const dem::DemSettings defaults;
  const double dt = dem::stable_time_step(sys, defaults.expected_contact_nodes, 0.25).chosen;
  dem::Engine engine(sys);
  bool touched = false;
  for (int i = 0; i < 200000; ++i) {
    engine.step(dt);
    if (engine.stats().contact_nodes > 0) touched = true;
    if (touched && engine.stats().contact_nodes == 0 && (sys.grains[0].position - sys.grains[1].position).norm() > 2.1 * kR) break;
  }
  ASSERT_TRUE(touched);
  EXPECT_LT(sys.grains[0].velocity.x(), 0.0);  // bounced back
  EXPECT_NEAR(kinetic(sys) / e0, 1.0, 0.005);
  EXPECT_LT((momentum(sys) - p0).norm(), 1e-12 * sys.grains[0].mass * 0.1);
}

TEST(Dynamics, TorqueFreeBodyConservesAngularMomentumAndFlipsAboutTheIntermediateAxis) {
  // Free rotation of a box (I1 < I2 < I3) spun about the intermediate axis with a 1e-3
  // perturbation: the splitting integrator keeps the lab angular momentum to round-off
  // (asserted 1e-6 relative over 1e5 steps) and the tennis-racket instability (growth rate
  // λ ≈ 48 1/s here) flips the spin within the 1 s simulated.
  dem::System sys;
  sys.shapes.push_back(test::box(Eigen::Vector3d(0.3e-3, 0.2e-3, 0.1e-3), 0.05e-3, 0.02e-3));
  sys.gravity.setZero();
  sys.material.global_damping = 0;
  dem::Grain g;
  sys.grains = {g};
  sys.assign_mass_properties();
  sys.grains[0].set_angular_velocity(Eigen::Vector3d(0.1, 100.0, 0.0));
  const Eigen::Vector3d L0 = sys.grains[0].rotation * sys.grains[0].body_momentum;
  const double E0 = kinetic(sys);
  dem::Engine engine(sys);
  double worst = 0, min_body_y = 1e9;
  for (int i = 0; i < 100000; ++i) {
    engine.step(1e-5);
    const dem::Grain& s = sys.grains[0];
    const Eigen::Vector3d L = s.rotation * s.body_momentum;
    worst = std::max(worst, (L - L0).norm() / L0.norm());
    min_body_y = std::min(min_body_y, s.body_momentum.y() / s.inertia.y());
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(min_body_y, -90.0);  // the spin about the intermediate axis reversed
  EXPECT_NEAR(kinetic(sys) / E0, 1.0, 1e-3);  // splitting keeps energy bounded
}

namespace {
// A box resting on an incline of angle θ; returns its velocity along the slope at `time`/2 and
// at `time`; `creep` gets the displacement along the slope at `time`/2 and at `time`.
// `wall_mu` >= 0 gives the incline a friction of its own (Wall::friction).
std::pair<double, double> slide(double theta, double mu, double gamma, double time,
                                std::pair<double, double>* creep = nullptr, double wall_mu = -1) {
  dem::System sys;
  const Eigen::Vector3d he(0.5e-3, 0.4e-3, 0.3e-3);
  sys.shapes.push_back(test::box(he, 0.1e-3, 0.05e-3));
  sys.material.friction = mu;
  sys.material.global_damping = gamma;
  const Eigen::Vector3d n(std::sin(theta), 0, std::cos(theta)), t(std::cos(theta), 0, -std::sin(theta));
  sys.walls.push_back(dem::Wall{"incline", Eigen::Vector3d::Zero(), n});
  sys.walls.back().friction = wall_mu;
  dem::Grain g;
  g.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()));
  sys.grains = {g};
  sys.assign_mass_properties();
  // Start at the static normal overlap so that the normal springs do not ring.
  int bottom = 0;
  for (const auto& p : sys.shapes[0].nodes) bottom += p.z() < -he.z() + 1e-12;
  const double delta = sys.grains[0].mass * 9.81 * std::cos(theta) / (bottom * sys.material.normal_stiffness);
  sys.grains[0].position = (he.z() - delta) * n;
  const Eigen::Vector3d x0 = sys.grains[0].position;
  dem::Engine engine(sys);
  const double dt = 5e-7;
  double v_half = 0, x_half = 0;
  bool half = false;
  while (engine.time < time) {
    engine.step(dt);
    if (!half && engine.time >= 0.5 * time) {
      half = true;
      v_half = sys.grains[0].velocity.dot(t);
      x_half = (sys.grains[0].position - x0).dot(t);
    }
  }
  if (creep) *creep = {x_half, (sys.grains[0].position - x0).dot(t)};
  return {v_half, sys.grains[0].velocity.dot(t)};
}
}  // namespace

TEST(Dynamics, BoxOnAnInclineSlidesAtGTimesSinMinusMuCos) {
  // tan 30° = 0.577 > μ = 0.3: a = g (sin θ − μ cos θ) = 2.356 m/s². Without damping, the
  // slope of v(t) between t/2 and t (after the shear springs reach the Coulomb cap) must be
  // within 2 % of it.
  const double theta = M_PI / 6, mu = 0.3, T = 0.02;
  const auto [v1, v2] = slide(theta, mu, 0.0, T);
  const double a = (v2 - v1) / (0.5 * T);
  EXPECT_NEAR(a / (9.81 * (std::sin(theta) - mu * std::cos(theta))), 1.0, 0.02);
}

TEST(Dynamics, AWallsOwnFrictionReplacesTheMaterialsOnIt) {
  // The grains' μ = 0.8 would hold the box (tan 30° = 0.577); the incline's own μ_w = 0.3 lets
  // it slide at g (sin θ − μ_w cos θ), within the 2 % of the test above.
  const double theta = M_PI / 6, T = 0.02;
  const auto [v1, v2] = slide(theta, 0.8, 0.0, T, nullptr, 0.3);
  EXPECT_NEAR((v2 - v1) / (0.5 * T) / (9.81 * (std::sin(theta) - 0.3 * std::cos(theta))), 1.0, 0.02);
}

TEST(Dynamics, BoxOnAnInclineStaysWhenTanThetaIsBelowMu) {
  // tan 30° = 0.577 < μ = 0.8: the box must not slide. Its only motion is the elastic shear
  // deflection, about m g sin θ / (n k_s) = 1e-10 m, ringing at the shear-spring frequency;
  // sliding would cover ½ a t² ≈ 1 mm. No drift between t/2 and t either.
  std::pair<double, double> creep;
  slide(M_PI / 6, 0.8, 20.0, 0.05, &creep);
  EXPECT_LT(std::fabs(creep.first), 1e-8);
  EXPECT_LT(std::fabs(creep.second), 1e-8);
  EXPECT_LT(std::fabs(creep.second - creep.first), 1e-9);
}

// The global damping acts on the translation and, unless rotational_damping sets it apart, on
// the rotation: a free grain (no gravity, no contact) moving and spinning keeps exactly what is
// not damped and loses what is as the centred form's factor ((1 − γΔt/2)/(1 + γΔt/2))^n
// (exp(−γt) to O(γΔt)²). Tolerances: 1e-12 relative, rounding over 2000 steps.
TEST(Dynamics, RotationalDampingActsOnTheRotationAlone) {
  auto run = [](double gamma, double gamma_r, Eigen::Vector3d& v, Eigen::Vector3d& w) {
    dem::System sys;
    sys.gravity.setZero();
    sys.shapes.push_back(test::sphere(0.5e-3, 300));
    sys.material.global_damping = gamma;
    sys.material.rotational_damping = gamma_r;
    dem::Grain g;
    g.velocity = Eigen::Vector3d(0.1, 0, 0);
    sys.grains = {g};
    sys.assign_mass_properties();
    sys.grains[0].set_angular_velocity(Eigen::Vector3d(0, 0, 50));
    dem::Engine engine(sys);
    for (int n = 0; n < 2000; ++n) engine.step(1e-5);
    v = sys.grains[0].velocity;
    w = sys.grains[0].angular_velocity;
  };
  const double f = std::pow((1 - 0.5 * 20 * 1e-5) / (1 + 0.5 * 20 * 1e-5), 2000);  // γ = 20 1/s over 0.02 s
  Eigen::Vector3d v, w;
  run(20, -1, v, w);  // the paper's convention: one γ on both
  EXPECT_NEAR(v.x(), 0.1 * f, 1e-12 * 0.1);
  EXPECT_NEAR(w.z(), 50 * f, 1e-12 * 50);
  run(20, 0, v, w);  // translation only
  EXPECT_NEAR(v.x(), 0.1 * f, 1e-12 * 0.1);
  EXPECT_NEAR(w.z(), 50, 1e-12 * 50);
  run(0, 20, v, w);  // rotation only
  EXPECT_NEAR(v.x(), 0.1, 1e-12 * 0.1);
  EXPECT_NEAR(w.z(), 50 * f, 1e-12 * 50);
  dem::Material bad;
  bad.rotational_damping = -2;
  EXPECT_THROW(bad.check(), ConfigError);
}
