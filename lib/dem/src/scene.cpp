#include "idem/dem/scene.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <optional>

#include "idem/core/error.hpp"
#include "idem/core/log.hpp"
#include "idem/core/strings.hpp"
#include "idem/levelset/grain_io.hpp"
#include "idem/levelset/grain_shape.hpp"

namespace idem::dem {

using config::Range;
using config::Section;

namespace {

// A material stiffness that may be "auto": a number in `spec`'s range, or, when the user gives
// none or "auto", automatic(scene) (recorded as auto).
config::Option<DemScene> stiffness(std::string key, double Material::*member, config::Spec spec,
                                   std::function<double(const DemScene&)> automatic) {
  return config::Option<DemScene>(
      std::move(key), spec,
      [member, spec, automatic](Section& s, const std::string& k, DemScene& o) {
        std::optional<double> v;
        s.read_auto(k, v, spec);
        o.material.*member = v ? *v : automatic(o);
      },
      [member, spec, automatic](const DemScene& o, const std::string& path) {
        const double v = o.material.*member;
        if (v != automatic(o) && !spec.range.contains(v)) throw ConfigError(cat(path, ": ", config::out_of_range(v, spec)));
      });
}

const config::Choices<std::string>& shape_types() {
  static const config::Choices<std::string> table = config::names(
      {{"sphere", "with radius"}, {"ellipsoid", "with semi_axes"}, {"box", "with half_extents"}, {"grain", "with file and id"}});
  return table;
}

}  // namespace

const config::OptionTable<ShapeSpec>& ShapeSpec::options() {
  using S = ShapeSpec;
  auto is = [](const char* type) { return [type](const S& s) { return s.type == type; }; };
  static const config::OptionTable<S> table{{
      config::choice("type", &S::type, shape_types()).required(),
      config::Option<S>{"radius", &S::radius, {"m", Range::positive()}}.when(is("sphere")).required(),
      config::Option<S>{"semi_axes", &S::semi_axes, {"m", Range::positive()}}.when(is("ellipsoid")).required(),
      config::Option<S>{"half_extents", &S::half_extents, {"m", Range::positive()}}.when(is("box")).required(),
      config::path("file", &S::file, {"", {}, "grains.h5 (grains.vdb beside it)"}).when(is("grain")).required(),
      config::Option<S>{"id", &S::id, {"", Range::at_least(1), "grain id in the file"}}.when(is("grain")).required(),
      config::Option<S>{"voxels_per_diameter", &S::voxels_per_diameter,
                        {"", Range::closed(4, 400), "rasterisation resolution"}}
          .when([](const S& s) { return s.type != "grain"; }),
      {"node_spacing", &S::node_spacing, {"m", Range::non_negative(), "surface node spacing; 0: default"}},
  }};
  return table;
}

const config::OptionTable<GrainSpec>& GrainSpec::options() {
  using G = GrainSpec;
  static const config::OptionTable<G> table{
      {
          config::Option<G>{"shape", &G::shape}.required(),
          config::Option<G>{"position", &G::position, {"m"}}.required(),
          {"velocity", &G::velocity, {"m/s"}},
          {"orientation", &G::orientation, {"", {}, "quaternion w, x, y, z; body to lab"}},
          {"angular_velocity", &G::angular_velocity, {"rad/s"}},
          {"fixed", &G::fixed, {"", {}, "held in place"}},
      },
      {
          {"orientation", [](const G& g) -> std::string {
             const auto& q = g.orientation;
             if (std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]) > 1e-12) return "";
             return "is the zero quaternion; use [1, 0, 0, 0] for no rotation";
           }},
      }};
  return table;
}

const config::OptionTable<WallSpec>& WallSpec::options() {
  using W = WallSpec;
  static const config::OptionTable<W> table{
      {
          {"name", &W::name},
          config::Option<W>{"point", &W::point, {"m"}}.required(),
          config::Option<W>{"normal", &W::normal, {"", {}, "towards the grains"}}.required(),
          {"velocity", &W::velocity, {"m/s"}},
      },
      {
          {"normal", [](const W& w) -> std::string {
             const auto& n = w.normal;
             return std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) > 1e-12 ? "" : "is the zero vector";
           }},
      }};
  return table;
}

const config::OptionTable<DemScene>& DemScene::options() {
  using D = DemScene;
  const config::OptionTable<Material>& material = Material::options();
  const config::OptionTable<levelset::ShapeOptions>& shape_options = levelset::ShapeOptions::options();
  static const config::OptionTable<D> material_keys{{
      {"density", &D::material, &Material::density, material.spec("density")},
      {"friction", &D::material, &Material::friction, material.spec("friction")},
      {"normal_stiffness", &D::material, &Material::normal_stiffness, material.spec("normal_stiffness")},
      {"poisson_ratio", &D::poisson_ratio, {"", Range::closed(0, 0.5), "for the automatic shear stiffness k_n/(2(1+nu))"}},
      stiffness("shear_stiffness", &Material::shear_stiffness,
                {"N/m", Range::non_negative(), "k_s per contact node; auto: k_n/(2(1+nu))"},
                [](const D& d) { return d.material.normal_stiffness / (2 * (1 + d.poisson_ratio)); }),
      {"global_damping", &D::material, &Material::global_damping, material.spec("global_damping")},
      stiffness("rotational_damping", &Material::rotational_damping,
                {"1/s", Range::non_negative(),
                 "global damping of the rotation; auto: global_damping (one damping on both, the paper's reading)"},
                [](const D&) { return -1.0; }),
      config::choice("contact_law", &D::material, &Material::law, contact_laws(), material.spec("contact_law")),
      // auto: from the shapes' mean diameter, in build().
      stiffness("normal_stiffness_per_area", &Material::normal_stiffness_per_area,
                {"N/m^3", Range::positive(), "traction law; auto: k_n over the area of a node at the default spacing"},
                [](const D&) { return 0.0; }),
      stiffness("shear_stiffness_per_area", &Material::shear_stiffness_per_area,
                {"N/m^3", Range::non_negative(), "traction law; auto: normal_stiffness_per_area/(2(1+nu))"},
                [](const D&) { return 0.0; }),
  }};
  static const config::OptionTable<D> level_sets{{
      {"smoothing", &D::smoothing, shape_options.spec("smoothing").with_doc("Gaussian sigma of phi")},
      {"node_spacing", &D::default_node_spacing,
       shape_options.spec("node_spacing").with_doc("default node spacing, fraction of the diameter")},
  }};
  // The named shapes, and the lists of grains and walls, each entry read by its own table.
  static const config::Option<D> shapes(
      "shapes", {},
      [](Section& scene, const std::string& key, D& d) {
        Section sh = scene.section(key, "named shapes that grains refer to");
        for (const auto& name : sh.user_keys()) {
          Section s = sh.section(name);
          ShapeSpec spec;
          spec.name = name;
          ShapeSpec::options().read(s, spec);
          d.shapes.push_back(spec);
        }
      },
      [](const D& d, const std::string& path) {
        for (const auto& s : d.shapes) ShapeSpec::options().check(s, path + "." + s.name);
      });
  static const config::Option<D> grains(
      "grains", {},
      [](Section& scene, const std::string& key, D& d) {
        const size_t n = scene.list_size(key);
        for (size_t i = 0; i < n; ++i) {
          Section g = scene.list_item(key, i);
          GrainSpec spec;
          GrainSpec::options().read(g, spec);
          d.grains.push_back(spec);
        }
      },
      [](const D& d, const std::string& path) {
        for (size_t i = 0; i < d.grains.size(); ++i) GrainSpec::options().check(d.grains[i], cat(path, "[", i, "]"));
      });
  static const config::Option<D> walls(
      "walls", {},
      [](Section& scene, const std::string& key, D& d) {
        const size_t n = scene.list_size(key);
        for (size_t i = 0; i < n; ++i) {
          Section w = scene.list_item(key, i);
          WallSpec spec;
          spec.name = cat("wall ", i);
          WallSpec::options().read(w, spec);
          d.walls.push_back(spec);
        }
      },
      [](const D& d, const std::string& path) {
        for (size_t i = 0; i < d.walls.size(); ++i) WallSpec::options().check(d.walls[i], cat(path, "[", i, "]"));
      });
  // Maps of wall name (or prefix*) to a value; which walls they match is known only with the
  // system (apply_wall_settings). A pattern is a name, or a non-empty prefix ending in '*'.
  static const auto is_pattern = [](const std::string& p) {
    return !p.empty() && p != "*" && p.find('*') >= p.size() - 1;
  };
  static const char* const kPatternRule = "a wall's name, or a prefix ending in '*' (side_*)";
  auto wall_map = [](const char* key, std::vector<WallSetting> D::*member, config::Spec spec) {
    return config::Option<D>(
        key, spec,
        [member, spec](Section& scene, const std::string& k, D& d) {
          if (!scene.has(k)) return;
          if (!scene.is_map(k)) scene.fail(k, "expected a map of wall names to values, e.g. {side_*: 0.1}");
          Section m = scene.section(k, spec.doc);
          for (const std::string& name : m.user_keys()) {
            if (!is_pattern(name)) m.fail(name, kPatternRule);
            WallSetting w;
            w.pattern = name;
            m.read(name, w.value, spec);
            (d.*member).push_back(w);
          }
        },
        [member, spec](const D& d, const std::string& path) {
          for (const WallSetting& w : d.*member) {
            if (!is_pattern(w.pattern)) throw ConfigError(cat(path, ".", w.pattern, ": ", kPatternRule));
            if (!spec.range.contains(w.value)) throw ConfigError(cat(path, ".", w.pattern, ": ", config::out_of_range(w.value, spec)));
          }
        });
  };
  static const config::Option<D> wall_friction =
      wall_map("wall_friction", &D::wall_friction,
               {"", Range::non_negative(),
                "Coulomb friction between the grains and the walls named (NAME or PREFIX*: mu); others: the material's"});
  static const config::Option<D> wall_release_time =
      wall_map("wall_release_time", &D::wall_release_time,
               {"s", Range::non_negative(), "when the walls named stop acting, as a gate (NAME or PREFIX*: s)"});
  static const config::OptionTable<D> table{
      {
          {"gravity", &D::gravity, {"m/s^2", {}, "gravitational acceleration"}},
          config::section("material", material_keys, "grain material and contact law (paper eqs. 6-12)"),
          config::section("level_sets", level_sets, "how primitive shapes become level sets"),
          shapes,
          grains,
          walls,
          wall_friction,
          wall_release_time,
      },
      {
          config::Rule<D>([](const D& d) -> config::Problem {
            std::vector<std::string> names;
            for (const auto& s : d.shapes) names.push_back(s.name);
            for (size_t i = 0; i < d.grains.size(); ++i) {
              const std::string& shape = d.grains[i].shape;
              if (std::find(names.begin(), names.end(), shape) != names.end()) continue;
              return {cat("grains[", i, "].shape"),
                      cat("unknown shape '", shape, "'",
                          names.empty() ? std::string("; the scene defines no shapes") : did_you_mean(shape, names),
                          names.empty() ? "" : cat(" (shapes: ", join(names), ")"))};
            }
            return {};
          }),
      }};
  return table;
}

void DemScene::read(config::Section& root) {
  Section scene = root.section("scene", "what is simulated");
  options().read(scene, *this);
  contact_law = contact_laws().name(material.law);
  Section m = scene.section("material");
  shear_given = m.has("shear_stiffness") || material.shear_stiffness_per_area > 0;
  traction_given = material.normal_stiffness_per_area > 0;
}

void DemScene::check() const { options().check(*this, "scene"); }

Shape to_dem_shape(const std::string& name, const levelset::GrainShape& g) {
  Shape s;
  s.name = name;
  s.phi = g.phi;
  s.nodes = g.nodes.position;
  s.node_area = g.nodes.area;
  s.volume = g.volume;
  s.inertia_per_density = g.principal_inertia;
  s.equivalent_diameter = g.equivalent_diameter;
  s.finalize();
  return s;
}

namespace {
Eigen::Vector3d vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }
}  // namespace

void complete_traction(Material& m, const std::vector<Shape>& shapes, double spacing_fraction, double poisson_ratio) {
  double dmean = 0;
  for (const auto& s : shapes) dmean += s.equivalent_diameter;
  dmean /= std::max<size_t>(shapes.size(), 1);
  const double s = spacing_fraction * dmean;
  const double area = std::sqrt(3.0) / 2.0 * s * s;
  if (m.normal_stiffness_per_area == 0) m.normal_stiffness_per_area = m.normal_stiffness / area;
  if (m.shear_stiffness_per_area == 0) m.shear_stiffness_per_area = m.normal_stiffness_per_area / (2 * (1 + poisson_ratio));
}

std::vector<Wall> box_walls(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  std::vector<Wall> out;
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) {
      Wall w;
      w.name = std::string(1, "xyz"[a]) + (side ? "max" : "min");
      w.point = side ? hi : lo;
      w.normal = Eigen::Vector3d::Zero();
      w.normal[a] = side ? -1 : 1;
      out.push_back(w);
    }
  return out;
}

System system_from_assembly(const io::Assembly& a, const Eigen::Vector3d& gravity) {
  System sys;
  sys.gravity = gravity;
  sys.material.density = a.material.density;
  sys.material.friction = a.material.friction;
  sys.material.normal_stiffness = a.material.normal_stiffness;
  sys.material.shear_stiffness = a.material.shear_stiffness;
  sys.material.global_damping = a.material.global_damping;
  for (size_t s = 0; s < a.shapes.size(); ++s) {
    levelset::GrainShape g = levelset::shape_from_row(a.shapes, s);
    g.phi = levelset::to_grid(a.level_sets[s]);
    sys.shapes.push_back(to_dem_shape(cat("shape ", s, " (grain ", a.shapes.id[s], ")"), g));
    // The series' last member (blend 1) is, by construction, each grain's sphere of equal volume
    // (assembly/morph.hpp): the opt-in analytic contact (simulate.analytic_spheres) may use it.
    if (a.blend >= 1.0) sys.shapes.back().sphere_radius = std::cbrt(3.0 * g.volume / (4.0 * M_PI));
  }
  for (size_t i = 0; i < a.grain_shape.size(); ++i) {
    Grain g;
    g.shape = static_cast<int>(a.grain_shape[i]);
    g.position = vec(a.position[i]);
    g.orientation = Eigen::Quaterniond(a.orientation[i][0], a.orientation[i][1], a.orientation[i][2], a.orientation[i][3]).normalized();
    g.velocity = vec(a.velocity[i]);
    sys.grains.push_back(g);
  }
  for (const auto& w : a.walls) {
    Wall wall;
    wall.name = w.name;
    wall.point = vec(w.point);
    wall.normal = vec(w.normal).normalized();
    wall.velocity = vec(w.velocity);
    wall.release_time = w.release_time;
    sys.walls.push_back(wall);
  }
  sys.assign_mass_properties();
  for (size_t i = 0; i < sys.grains.size(); ++i) sys.grains[i].set_angular_velocity(vec(a.angular_velocity[i]));
  return sys;
}

System DemScene::build() const {
  check();
  System sys;
  sys.gravity = vec(gravity);
  sys.material = material;
  std::map<std::string, int> index;
  std::vector<Eigen::Quaterniond> reference;  // shape body frame -> the frame grains refer to
  std::vector<Eigen::Vector3d> offset;        // centre of mass in that frame
  for (const auto& spec : shapes) {
    levelset::ShapeOptions o;
    o.smoothing = smoothing;
    o.node_spacing = default_node_spacing;
    levelset::GrainShape g;
    if (spec.type == "sphere") {
      g = levelset::make_sphere(spec.radius, spec.voxels_per_diameter, spec.node_spacing, o);
    } else if (spec.type == "ellipsoid") {
      g = levelset::make_ellipsoid(vec(spec.semi_axes), spec.voxels_per_diameter, spec.node_spacing, o);
    } else if (spec.type == "box") {
      g = levelset::make_box(vec(spec.half_extents), spec.voxels_per_diameter, spec.node_spacing, o);
    } else {
      g = levelset::load_grain_shape(spec.file, static_cast<std::uint32_t>(spec.id));
      g.orientation = Eigen::Quaterniond::Identity();  // grains refer to the stored principal frame
      g.centroid.setZero();
    }
    index[spec.name] = static_cast<int>(sys.shapes.size());
    sys.shapes.push_back(to_dem_shape(spec.name, g));
    if (spec.type == "sphere") sys.shapes.back().sphere_radius = spec.radius;
    reference.push_back(g.orientation);
    offset.push_back(g.centroid);
    log::debug("shape '", spec.name, "': ", sys.shapes.back().nodes.size(), " nodes, d = ",
               sys.shapes.back().equivalent_diameter, " m");
  }
  if (material.law == ContactLaw::kTraction) complete_traction(sys.material, sys.shapes, default_node_spacing, poisson_ratio);
  for (const auto& spec : grains) {
    Grain g;
    g.shape = index.at(spec.shape);
    Eigen::Quaterniond q(spec.orientation[0], spec.orientation[1], spec.orientation[2], spec.orientation[3]);
    q.normalize();
    g.orientation = (q * reference[g.shape]).normalized();
    g.position = vec(spec.position) + q * offset[g.shape];
    g.velocity = vec(spec.velocity);
    g.fixed = spec.fixed;
    sys.grains.push_back(g);
  }
  for (const auto& spec : walls) {
    Wall w;
    w.name = spec.name;
    w.point = vec(spec.point);
    w.normal = vec(spec.normal).normalized();
    w.velocity = vec(spec.velocity);
    sys.walls.push_back(w);
  }
  sys.assign_mass_properties();
  for (size_t i = 0; i < grains.size(); ++i) sys.grains[i].set_angular_velocity(vec(grains[i].angular_velocity));
  for (const std::string& line : apply_wall_settings(sys)) log::info("walls: ", line);
  return sys;
}

std::vector<std::string> DemScene::apply_wall_settings(System& sys) const {
  std::vector<std::string> lines;
  auto apply = [&](const char* key, const std::vector<WallSetting>& settings, auto field, auto current) {
    for (const WallSetting& s : settings) {
      const bool prefix = !s.pattern.empty() && s.pattern.back() == '*';
      const std::string stem = prefix ? s.pattern.substr(0, s.pattern.size() - 1) : s.pattern;
      std::vector<std::string> names, was;
      for (Wall& w : sys.walls) {
        if (prefix ? w.name.rfind(stem, 0) != 0 : w.name != stem) continue;
        names.push_back(w.name);
        was.push_back(config::format_number(current(w)));
        field(w) = s.value;
      }
      if (names.empty()) {
        std::vector<std::string> all;
        for (const Wall& w : sys.walls) all.push_back(w.name);
        throw ConfigError(cat("scene.", key, ".", s.pattern, ": matches no wall",
                              all.empty() ? std::string(" (there are none)") : cat(" (walls: ", join(all), ")")));
      }
      lines.push_back(cat("scene.", key, ".", s.pattern, ": ", config::format_number(s.value), " on ", join(names), " (was ",
                          join(was), ")"));
    }
  };
  apply("wall_friction", wall_friction, [](Wall& w) -> double& { return w.friction; },
        [&](const Wall& w) { return w.coulomb(sys.material); });
  apply("wall_release_time", wall_release_time, [](Wall& w) -> double& { return w.release_time; },
        [](const Wall& w) { return w.release_time; });
  return lines;
}

}  // namespace idem::dem
