// The DEM system: shapes, grains, walls, material and gravity (paper §2.2, eqs. 3-15).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "idem/dem/shape.hpp"
#include "idem/io/options.hpp"

namespace idem::dem {

// How the normal (and shear) stiffness of a contact node is set.
enum class ContactLaw {
  kPerNode,   // the paper's law: every contact node is a spring of k_n (N/m); the contact
              // stiffness grows with the node count (Feldfogel et al. 2023)
  kTraction,  // a traction law: node stiffness = stiffness per area (N/m³) × the node's area,
              // so the contact stiffness converges as the nodes are refined
};

// The laws' one name table ("per_node", "traction"), for scene.material.contact_law.
const config::Choices<ContactLaw>& contact_laws();

struct Material {
  double density = 2500;            // kg/m³, ρ_s
  double friction = 0.5;            // μ, Coulomb coefficient (eq. 12)
  double normal_stiffness = 2000;   // N/m, k_n per contact node (per-node law, eq. 6)
  double shear_stiffness = 800;     // N/m, k_s = k_n / (2(1+ν)), ν = 0.25 (eq. 11)
  double global_damping = 20;       // 1/s, γ (centred form, engine.hpp), on the translation
  // 1/s, γ_r on the rotation (the angular momentum); < 0: γ, one global damping on both (the
  // reading of the paper's single "global damping", and what idem did before this setting).
  double rotational_damping = -1;
  double rotation_damping() const { return rotational_damping >= 0 ? rotational_damping : global_damping; }
  ContactLaw law = ContactLaw::kPerNode;
  double normal_stiffness_per_area = 0;  // N/m³, traction law
  double shear_stiffness_per_area = 0;   // N/m³, traction law

  // Every field with its unit and range, named as the keys of scene.material (options.hpp).
  static const config::OptionTable<Material>& options();
  // ConfigError "material.FIELD: ..." unless every value is usable (the Engine checks it).
  void check() const;
};

// A plane; the grains live on the side its normal points to.
struct Wall {
  std::string name;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   // m
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // m/s (a moving wall)
  bool active = true;                                  // false: not a contact partner
  double release_time = -1;                            // s; from then on inactive (a gate); < 0: never
  double friction = -1;  // μ between the grains and this wall; < 0: the material's (grain on grain)
  double coulomb(const Material& m) const { return friction >= 0 ? friction : m.friction; }
};

struct Grain {
  int shape = 0;
  double mass = 0;                                   // kg
  Eigen::Vector3d inertia = Eigen::Vector3d::Ones();  // principal moments, kg m²
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // centre of mass, lab, m
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // body -> lab
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // m/s, lab
  Eigen::Vector3d body_momentum = Eigen::Vector3d::Zero();  // angular momentum, body frame, kg m²/s
  bool fixed = false;                                // never moves (a support)

  // Derived from the state above (update_derived()).
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // body -> lab
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // rad/s, lab

  // Forces from outside the DEM (the fluid), set before each step; lab frame.
  Eigen::Vector3d external_force = Eigen::Vector3d::Zero();
  Eigen::Vector3d external_torque = Eigen::Vector3d::Zero();

  void update_derived() {
    rotation = orientation.toRotationMatrix();
    angular_velocity = rotation * body_momentum.cwiseQuotient(inertia);
  }
  void set_angular_velocity(const Eigen::Vector3d& omega_lab) {
    rotation = orientation.toRotationMatrix();
    body_momentum = inertia.cwiseProduct(rotation.transpose() * omega_lab);
    angular_velocity = omega_lab;
  }
  double kinetic_energy() const {
    return 0.5 * mass * velocity.squaredNorm() + 0.5 * body_momentum.cwiseAbs2().cwiseQuotient(inertia).sum();
  }
};

struct System {
  std::vector<Shape> shapes;
  std::vector<Grain> grains;
  std::vector<Wall> walls;
  Material material;
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.81);  // m/s²

  // Sets each grain's mass and inertia from its shape and the material density.
  void assign_mass_properties();
};

}  // namespace idem::dem
