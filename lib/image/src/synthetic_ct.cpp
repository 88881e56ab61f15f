#include "idem/image/synthetic_ct.hpp"

#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <opencv2/imgproc.hpp>
#include <set>

#include "idem/core/error.hpp"
#include "idem/core/interrupt.hpp"
#include "idem/core/log.hpp"
#include "idem/core/progress.hpp"
#include "idem/core/random.hpp"
#include "idem/core/strings.hpp"
#include "idem/core/timer.hpp"
#include "idem/image/tiff_stack.hpp"
#include "idem/io/atomic_output.hpp"
#include "idem/io/tool.hpp"

namespace idem::image {

namespace fs = std::filesystem;
using config::Range;
using config::Spec;

const config::OptionTable<SyntheticCtOptions>& SyntheticCtOptions::options() {
  using O = SyntheticCtOptions;
  static const config::OptionTable<O> table{
      {
          {"seed", &O::seed, {"", Range::at_least(0), "random seed; the same seed gives identical files"}},
          {"size", &O::size, {"voxels", Range::closed(8, 2048), "image size along x, y, z"}},
          {"voxel_size", &O::voxel_size, {"m", Range::positive(), "edge of a cubic voxel"}},
          {"grain_count", &O::grain_count, {"", Range::closed(1, 100000), "grains placed in the box"}},
          {"mean_diameter", &O::mean_diameter, {"m", Range::positive(), "median equal-volume diameter"}},
          {"diameter_spread", &O::diameter_spread, {"", Range::closed(0, 1), "standard deviation of ln(d)"}},
          {"elongation", &O::elongation, {"", Range::open_closed(0.2, 1), "mean b/a"}},
          {"flatness", &O::flatness, {"", Range::open_closed(0.2, 1), "mean c/b"}},
          {"axis_ratio_spread", &O::axis_ratio_spread, {"", Range::closed(0, 0.3), "sd of b/a and c/b"}},
          {"roughness", &O::roughness, {"", Range::closed(0, 0.4), "sd of the log-radius perturbation"}},
          {"spectral_exponent", &O::spectral_exponent, {"", Range::closed(0, 8), "C_l ~ l^-nu"}},
          {"max_degree", &O::max_degree, {"", Range::closed(2, 40), "highest spherical-harmonic degree"}},
          {"contact_overlap", &O::contact_overlap, {"", Range::closed(0, 0.3), "packing overlap, fraction of the radius sum"}},
          {"pore_level", &O::pore_level, {"", Range::closed(0, 1), "pore intensity, fraction of 65535"}},
          {"solid_level", &O::solid_level, {"", Range::closed(0, 1), "grain intensity, fraction of 65535"}},
          {"grain_level_spread", &O::grain_level_spread, {"", Range::closed(0, 0.5), "grain-to-grain intensity sd"}},
          {"blur", &O::blur, {"voxels", Range::closed(0, 5), "point-spread function sd"}},
          {"noise", &O::noise, {"", Range::closed(0, 0.5), "noise sd, fraction of 65535"}},
          {"drift", &O::drift, {"", Range::closed(-0.5, 0.5), "relative intensity change along z"}},
          {"cupping", &O::cupping, {"", Range::closed(0, 0.5), "relative dip at the axis"}},
          {"supersampling", &O::supersampling, {"", Range::closed(1, 6), "sub-samples per voxel edge"}},
          {"min_diameter", &O::min_diameter, {"m", Range::non_negative(), "smallest grain diameter, redrawn below (0: none)"}},
          {"max_diameter", &O::max_diameter, {"m", Range::non_negative(), "largest grain diameter, redrawn above (0: none)"}},
          {"shell_fraction", &O::shell_fraction, {"", Range::closed(0, 1), "fraction of the grains that are hollow shells"}},
          {"shell_thickness", &O::shell_thickness, {"", Range::closed(0.02, 0.95), "shell wall, fraction of the grain radius"}},
          {"shell_opening", &O::shell_opening, {"", Range::closed(0, 0.9), "fraction of each shell cut away by a plane"}},
          {"pores_per_grain", &O::pores_per_grain, {"", Range::closed(0, 50), "mean intragranular pores per grain (Poisson)"}},
          {"pore_radius", &O::pore_radius, {"", Range::open_closed(0, 0.5), "median pore radius, fraction of the grain radius"}},
          {"pore_radius_spread", &O::pore_radius_spread, {"", Range::closed(0, 1), "standard deviation of ln(pore radius)"}},
          {"dust_count", &O::dust_count, {"", Range::closed(0, 1000000), "dust fragments added to the grains"}},
          {"dust_min_diameter", &O::dust_min_diameter, {"m", Range::positive(), "smallest dust diameter"}},
          {"dust_max_diameter", &O::dust_max_diameter, {"m", Range::positive(), "largest dust diameter"}},
      },
      {
          {"solid_level", [](const O& o) -> std::string { return o.solid_level > o.pore_level ? "" : "must be above pore_level"; }},
          {"max_diameter", [](const O& o) -> std::string {
             return o.min_diameter > 0 && o.max_diameter > 0 && !(o.max_diameter > o.min_diameter)
                        ? "must be above min_diameter"
                        : "";
           }},
          // The redrawing must find diameters in [min, max] often enough: at least 1 draw in 1000.
          config::Rule<O>([](const O& o) -> config::Problem {
            auto cdf = [&](double d) {
              return 0.5 * std::erfc(-std::log(d / o.mean_diameter) / (o.diameter_spread * std::sqrt(2.0)));
            };
            double mass = 1;
            if (o.diameter_spread == 0)
              mass = (o.min_diameter > 0 && o.mean_diameter < o.min_diameter) ||
                             (o.max_diameter > 0 && o.mean_diameter > o.max_diameter)
                         ? 0
                         : 1;
            else
              mass = (o.max_diameter > 0 ? cdf(o.max_diameter) : 1.0) - (o.min_diameter > 0 ? cdf(o.min_diameter) : 0.0);
            if (mass >= 1e-3) return {};
            return {o.min_diameter > 0 ? "min_diameter" : "max_diameter",
                    cat("leaves only ", mass,
                        " of the log-normal diameters in [min_diameter, max_diameter]; at least 0.001 is needed")};
          }),
          {"dust_max_diameter", [](const O& o) -> std::string {
             return o.dust_count > 0 && o.dust_max_diameter < o.dust_min_diameter ? "must not be below dust_min_diameter"
                                                                                   : "";
           }},
          {"dust_min_diameter", [](const O& o) -> std::string {
             if (o.dust_count == 0 || o.dust_min_diameter / o.voxel_size >= 1) return "";
             return cat("is only ", o.dust_min_diameter / o.voxel_size, " voxels; at least 1 is needed");
           }},
          {"mean_diameter", [](const O& o) -> std::string {
             const double d_vox = o.mean_diameter / o.voxel_size;
             if (d_vox < 4) return cat("is only ", d_vox, " voxels; at least 4 are needed");
             if (d_vox > *std::min_element(o.size.begin(), o.size.end()))
               return cat("(", d_vox, " voxels) is larger than the image");
             return "";
           }},
      }};
  return table;
}

void SyntheticCtOptions::read(config::Section& root) {
  config::Section s = root.section("synth_ct", "synthetic CT scan of a sand pack");
  options().read(s, *this);
}

void SyntheticCtOptions::check() const { options().check(*this, "synth_ct"); }

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kTheta = 48;  // radial-function table resolution
constexpr int kPhi = 96;

// One grain: centre (voxel units), rotation (lab -> body), tabulated radial function r(θ, φ).
struct Shape {
  Eigen::Vector3d centre;
  Eigen::Matrix3d lab_to_body;
  double radius = 0;      // equal-volume radius, voxels
  double max_radius = 0;  // voxels
  double level = 1;       // relative intensity
  std::vector<float> table;  // kTheta+1 rows (θ = 0..π) x kPhi+1 columns (φ = 0..2π)
  // Void space inside the outer surface: a shell's cavity and cut-away part, pores.
  bool shell = false;
  double wall = 0;            // voxels, shell wall thickness
  bool cut = false;           // whether the shell is opened by a plane
  Eigen::Vector3d cut_normal = Eigen::Vector3d::UnitZ();  // lab frame; cut away where n·(x - c) > offset
  double cut_offset = 0;      // voxels
  struct Pore {
    Eigen::Vector3d offset;   // voxels, from the centre (lab frame)
    double radius = 0;        // voxels
  };
  std::vector<Pore> pores;

  // Bounds of the table in each of its cells (the bilinear r lies between them), and overall.
  std::vector<float> cell_min, cell_max;  // kTheta x kPhi
  double min_radius = 0;  // voxels

  static double polar(const Eigen::Vector3d& u_body) { return std::acos(std::clamp(u_body.z(), -1.0, 1.0)); }
  static double azimuth(const Eigen::Vector3d& u_body) {
    double phi = std::atan2(u_body.y(), u_body.x());
    if (phi < 0) phi += 2 * kPi;
    return phi;
  }
  double r(const Eigen::Vector3d& u_body) const { return r_at(polar(u_body), azimuth(u_body)); }
  double r_at(double theta, double phi) const {
    const double ft = theta / kPi * kTheta, fp = phi / (2 * kPi) * kPhi;
    const int it = std::min(static_cast<int>(ft), kTheta - 1), ip = std::min(static_cast<int>(fp), kPhi - 1);
    const double wt = ft - it, wp = fp - ip;
    const float* row0 = &table[static_cast<size_t>(it) * (kPhi + 1)];
    const float* row1 = row0 + (kPhi + 1);
    return (1 - wt) * ((1 - wp) * row0[ip] + wp * row0[ip + 1]) + wt * ((1 - wp) * row1[ip] + wp * row1[ip + 1]);
  }
  // |x - c| / r(direction): below 1 inside the grain.
  double ratio(const Eigen::Vector3d& x) const {
    const Eigen::Vector3d v = x - centre;
    const double d = v.norm();
    if (d < 1e-12) return 0.0;
    return d / r(lab_to_body * (v / d));
  }
  // The cell bounds (lo, hi) of r over every direction within `alpha` of (theta, phi), a cap of
  // the sphere: its polar range is theta ± alpha, its azimuth range phi ± asin(sin alpha /
  // sin theta) (the whole circle when it holds a pole). Small margins cover rounding.
  void bounds(double theta, double phi, double alpha, double& lo, double& hi) const {
    const double t0 = theta - alpha - 1e-6, t1 = theta + alpha + 1e-6;
    bool full_phi = !(t0 > 0 && t1 < kPi);
    double dphi = 0;
    if (!full_phi) {
      const double sr = std::sin(alpha) / std::sin(theta);
      if (sr > 0.9) full_phi = true;
      else dphi = std::asin(sr) + 1e-6;
    }
    const int it0 = t0 <= 0 ? 0 : std::min(static_cast<int>(t0 / kPi * kTheta), kTheta - 1);
    const int it1 = t1 >= kPi ? kTheta - 1 : std::min(static_cast<int>(t1 / kPi * kTheta), kTheta - 1);
    long ip0 = 0, ip1 = kPhi - 1;
    if (!full_phi) {
      ip0 = static_cast<long>(std::floor((phi - dphi) / (2 * kPi) * kPhi));
      ip1 = static_cast<long>(std::floor((phi + dphi) / (2 * kPi) * kPhi));
      if (ip1 - ip0 + 1 >= kPhi) ip0 = 0, ip1 = kPhi - 1;
    }
    float l = std::numeric_limits<float>::max(), h = 0;
    for (int it = it0; it <= it1; ++it)
      for (long ip = ip0; ip <= ip1; ++ip) {
        const size_t c = static_cast<size_t>(it) * kPhi + static_cast<size_t>(((ip % kPhi) + kPhi) % kPhi);
        l = std::min(l, cell_min[c]);
        h = std::max(h, cell_max[c]);
      }
    lo = l;
    hi = h;
  }
  void tabulate_bounds() {
    cell_min.resize(static_cast<size_t>(kTheta) * kPhi);
    cell_max.resize(cell_min.size());
    min_radius = table[0];
    for (int it = 0; it < kTheta; ++it)
      for (int ip = 0; ip < kPhi; ++ip) {
        const float* row0 = &table[static_cast<size_t>(it) * (kPhi + 1)];
        const float* row1 = row0 + (kPhi + 1);
        const size_t c = static_cast<size_t>(it) * kPhi + ip;
        cell_min[c] = std::min({row0[ip], row0[ip + 1], row1[ip], row1[ip + 1]});
        cell_max[c] = std::max({row0[ip], row0[ip + 1], row1[ip], row1[ip + 1]});
        min_radius = std::min(min_radius, static_cast<double>(cell_min[c]));
      }
  }
  bool hollow() const { return shell || !pores.empty(); }
  // Whether no point within `reach` of x (offset v from the centre) can be void: a solid grain
  // with no pore that near.
  bool solid_near(const Eigen::Vector3d& v, double reach) const {
    if (shell) return false;
    for (const Pore& p : pores)
      if ((v - p.offset).norm() <= p.radius + reach + 1e-9) return false;
    return true;
  }
  // Whether x, where ratio(x) = `ratio` (below 1: inside the outer surface), is void: in the
  // shell's cavity (less than `wall` inside the outer surface along the ray from the centre),
  // on the cut-away side of its plane, or in a pore.
  bool void_at(const Eigen::Vector3d& x, double ratio) const {
    const Eigen::Vector3d v = x - centre;
    if (shell) {
      if (cut && cut_normal.dot(v) > cut_offset) return true;
      if (ratio <= 0) return true;  // at the centre
      const double d = v.norm();
      if (d < d / ratio - wall) return true;
    }
    for (const Pore& p : pores)
      if ((v - p.offset).squaredNorm() < p.radius * p.radius) return true;
    return false;
  }
};

// Stream constants for the features' own random streams (hash64(seed, constant[, grain])).
constexpr std::uint64_t kShellStream = 0x7368656c6cull;  // "shell"
constexpr std::uint64_t kPoreStream = 0x706f726573ull;   // "pores"
constexpr std::uint64_t kDustStream = 0x64757374ull;     // "dust"

Eigen::Vector3d random_direction(Rng& rng) {
  Eigen::Vector3d u;
  do u = Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
  while (u.squaredNorm() < 1e-12);
  return u.normalized();
}

// Poisson-distributed count with the given mean (Knuth's product of uniforms; means are small).
int poisson(Rng& rng, double mean) {
  const double limit = std::exp(-mean);
  int k = 0;
  double p = rng.uniform();
  while (p > limit) {
    ++k;
    p *= rng.uniform();
  }
  return k;
}

// Real orthonormal spherical harmonic Y_lm(θ, φ).
double real_sh(int l, int m, double theta, double phi) {
  const double p = std::sph_legendre(l, std::abs(m), theta);
  if (m == 0) return p;
  return m > 0 ? std::sqrt(2.0) * p * std::cos(m * phi) : std::sqrt(2.0) * p * std::sin(-m * phi);
}

// Real spherical harmonics of degrees 2..L at every node of the radial-function table,
// [node][coefficient], computed once for all grains.
struct ShBasis {
  int count = 0;  // coefficients per node
  std::vector<double> values;
  explicit ShBasis(int max_degree) {
    count = (max_degree + 1) * (max_degree + 1) - 4;
    values.resize(static_cast<size_t>(kTheta + 1) * (kPhi + 1) * count);
    for (int it = 0; it <= kTheta; ++it) {
      const double theta = kPi * it / kTheta;
      for (int ip = 0; ip <= kPhi; ++ip) {
        const double phi = 2 * kPi * ip / kPhi;
        double* row = &values[(static_cast<size_t>(it) * (kPhi + 1) + ip) * count];
        int k = 0;
        for (int l = 2; l <= max_degree; ++l)
          for (int m = -l; m <= l; ++m) row[k++] = real_sh(l, m, theta, phi);
      }
    }
  }
};

Shape make_shape(const SyntheticCtOptions& o, const ShBasis& basis, Rng& rng, double radius) {
  Shape s;
  s.radius = radius;
  // Base ellipsoid with abc = 1.
  const double ba = std::clamp(rng.normal(o.elongation, o.axis_ratio_spread), 0.3, 1.0);
  const double cb = std::clamp(rng.normal(o.flatness, o.axis_ratio_spread), 0.3, 1.0);
  const double a = std::cbrt(1.0 / (ba * ba * cb)), b = a * ba, c = b * cb;
  // Gaussian random sphere coefficients.
  double norm = 0;
  for (int l = 2; l <= o.max_degree; ++l) norm += (2 * l + 1) / (4 * kPi) * std::pow(l, -o.spectral_exponent);
  const double c0 = norm > 0 ? o.roughness * o.roughness / norm : 0;
  std::vector<double> coeffs;
  for (int l = 2; l <= o.max_degree; ++l)
    for (int m = -l; m <= l; ++m) coeffs.push_back(std::sqrt(c0 * std::pow(l, -o.spectral_exponent)) * rng.normal());
  s.table.resize(static_cast<size_t>(kTheta + 1) * (kPhi + 1));
  double volume = 0;  // (1/3) ∫ r³ dΩ
  for (int it = 0; it <= kTheta; ++it) {
    const double theta = kPi * it / kTheta;
    for (int ip = 0; ip <= kPhi; ++ip) {
      const double phi = 2 * kPi * ip / kPhi;
      const Eigen::Vector3d u(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      const double e = 1.0 / std::sqrt(u.x() * u.x() / (a * a) + u.y() * u.y() / (b * b) + u.z() * u.z() / (c * c));
      const double* y = &basis.values[(static_cast<size_t>(it) * (kPhi + 1) + ip) * basis.count];
      double sh = 0;
      for (int k = 0; k < basis.count; ++k) sh += coeffs[k] * y[k];
      const double r = e * std::exp(sh - 0.5 * o.roughness * o.roughness);
      s.table[static_cast<size_t>(it) * (kPhi + 1) + ip] = static_cast<float>(r);
      if (ip < kPhi) {
        const double dtheta = kPi / kTheta, dphi = 2 * kPi / kPhi;
        const double w = (it == 0 || it == kTheta) ? 0.5 : 1.0;
        volume += w * r * r * r / 3.0 * std::sin(theta) * dtheta * dphi;
      }
    }
  }
  // Scale to the equal-volume radius.
  const double scale = radius / std::cbrt(volume / (4.0 / 3.0 * kPi));
  double rmax = 0;
  for (auto& v : s.table) {
    v = static_cast<float>(v * scale);
    rmax = std::max(rmax, static_cast<double>(v));
  }
  s.max_radius = rmax;
  s.tabulate_bounds();
  // Uniform random rotation (Shoemake 1992).
  const double u1 = rng.uniform(), u2 = rng.uniform(), u3 = rng.uniform();
  Eigen::Quaterniond q(std::sqrt(u1) * std::cos(2 * kPi * u3), std::sqrt(1 - u1) * std::sin(2 * kPi * u2),
                       std::sqrt(1 - u1) * std::cos(2 * kPi * u2), std::sqrt(u1) * std::sin(2 * kPi * u3));
  q.normalize();
  s.lab_to_body = q.toRotationMatrix().transpose();
  s.level = 1.0 + o.grain_level_spread * rng.normal();
  return s;
}

// The pairs of grains (i < j, in the double loop's order) that may overlap in the packing before
// any grain moves by half the skin from where it was when the list was built: a Verlet list,
// found on a uniform cell grid. Every pair left out is one for which the relaxation below would
// find dist >= target and do nothing, so visiting only these pairs does exactly the double
// loop's floating-point operations in the same order, and the packing keeps its bits.
class PairList {
 public:
  // reach: per grain, the largest centre distance, minus the other's, at which it acts (voxels).
  void build(const std::vector<Shape>& shapes, const std::vector<double>& reach, const std::array<double, 3>& box,
             double skin) {
    const size_t n = shapes.size();
    skin_ = skin;
    built_at_.resize(n);
    for (size_t k = 0; k < n; ++k) built_at_[k] = shapes[k].centre;
    // Cells about twice the mean reach, at most 64 a side.
    double mean = 0;
    for (double r : reach) mean += r;
    mean = n ? mean / n : 1.0;
    double h = 2 * (mean + 0.5 * skin);
    for (int a = 0; a < 3; ++a) h = std::max(h, box[a] / 64);
    std::array<long, 3> cells{};
    for (int a = 0; a < 3; ++a) cells[a] = std::max<long>(1, static_cast<long>(std::ceil(box[a] / h)));
    auto cell_range = [&](size_t k, std::array<long, 3>& lo, std::array<long, 3>& hi) {
      const double half = reach[k] + 0.5 * skin;
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::clamp(static_cast<long>(std::floor((shapes[k].centre[a] - half) / h)), 0L, cells[a] - 1);
        hi[a] = std::clamp(static_cast<long>(std::floor((shapes[k].centre[a] + half) / h)), 0L, cells[a] - 1);
      }
    };
    // Each grain in every cell its reach (plus half the skin) covers, in ascending order.
    const size_t ncells = static_cast<size_t>(cells[0] * cells[1] * cells[2]);
    std::vector<std::vector<std::uint32_t>> members(ncells);
    std::array<long, 3> lo, hi;
    for (size_t k = 0; k < n; ++k) {
      cell_range(k, lo, hi);
      for (long z = lo[2]; z <= hi[2]; ++z)
        for (long y = lo[1]; y <= hi[1]; ++y)
          for (long x = lo[0]; x <= hi[0]; ++x)
            members[static_cast<size_t>((z * cells[1] + y) * cells[0] + x)].push_back(static_cast<std::uint32_t>(k));
    }
    pairs_.clear();
    std::vector<std::uint32_t> seen(n, std::numeric_limits<std::uint32_t>::max()), candidates;
    for (size_t i = 0; i < n; ++i) {
      cell_range(i, lo, hi);
      candidates.clear();
      for (long z = lo[2]; z <= hi[2]; ++z)
        for (long y = lo[1]; y <= hi[1]; ++y)
          for (long x = lo[0]; x <= hi[0]; ++x)
            for (std::uint32_t j : members[static_cast<size_t>((z * cells[1] + y) * cells[0] + x)])
              if (j > i && seen[j] != i) {
                seen[j] = static_cast<std::uint32_t>(i);
                candidates.push_back(j);
              }
      std::sort(candidates.begin(), candidates.end());
      for (std::uint32_t j : candidates) {
        const double limit = reach[i] + reach[j] + skin;
        if ((shapes[j].centre - shapes[i].centre).squaredNorm() < limit * limit)
          pairs_.emplace_back(static_cast<std::uint32_t>(i), j);
      }
    }
  }
  // Whether some grain has moved far enough since the build that a pair may be missing
  // (0.45 of the skin, not 0.5, leaves a margin far above rounding).
  bool stale(const std::vector<Shape>& shapes) const {
    const double limit2 = 0.45 * skin_ * 0.45 * skin_;
    for (size_t k = 0; k < shapes.size(); ++k)
      if ((shapes[k].centre - built_at_[k]).squaredNorm() > limit2) return true;
    return false;
  }
  const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs() const { return pairs_; }

 private:
  double skin_ = 0;
  std::vector<Eigen::Vector3d> built_at_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs_;
};

// Packs equal-volume spheres (centres already placed at random) in the box by growth and
// pairwise relaxation.
double pack(std::vector<Shape>& shapes, const std::array<double, 3>& box, double overlap) {
  const size_t n = shapes.size();
  auto clamp_in = [&](Shape& s, double scale) {
    for (int k = 0; k < 3; ++k) {
      const double m = std::min(0.9 * s.radius * scale, 0.5 * box[k]);
      s.centre[k] = std::clamp(s.centre[k], m, box[k] - m);
    }
  };
  std::vector<Eigen::Vector3d> shift(n);
  std::vector<double> reach(n);
  double mean_radius = 0;
  for (const auto& s : shapes) mean_radius += s.radius / n;
  PairList list;
  double worst = 0;
  const int stages = 30;
  for (int stage = 1; stage <= stages; ++stage) {
    const double scale = 0.4 + 0.6 * stage / stages;
    for (size_t k = 0; k < n; ++k) reach[k] = shapes[k].radius * scale * (1.0 - overlap);
    const double skin = 0.5 * mean_radius * scale;
    list.build(shapes, reach, box, skin);
    for (int iter = 0; iter < 400; ++iter) {
      check_interrupt();
      if (iter > 0 && list.stale(shapes)) list.build(shapes, reach, box, skin);
      worst = 0;
      for (auto& v : shift) v.setZero();
      for (const auto& [i, j] : list.pairs()) {
        Eigen::Vector3d d = shapes[j].centre - shapes[i].centre;
        const double sum = (shapes[i].radius + shapes[j].radius) * scale;
        const double target = sum * (1.0 - overlap);
        const double dist2 = d.squaredNorm();
        if (dist2 >= target * target) continue;
        double dist = std::sqrt(dist2);
        if (dist < 1e-9) {
          d = Eigen::Vector3d(1, 0, 0);
          dist = 1e-9;
        }
        const double excess = target - dist;
        worst = std::max(worst, excess / sum);
        const Eigen::Vector3d push = 0.5 * excess * d / dist;
        shift[i] -= push;
        shift[j] += push;
      }
      for (size_t i = 0; i < n; ++i) {
        shapes[i].centre += 0.6 * shift[i];
        clamp_in(shapes[i], scale);
      }
      if (worst < 2e-3) break;
    }
  }
  return worst;
}

// A hollow shell: wall and opening plane from the grain's own stream.
void make_shell(const SyntheticCtOptions& o, std::uint64_t grain, Shape& s) {
  Rng rng(hash64(static_cast<std::uint64_t>(o.seed), kShellStream, grain));
  if (!(rng.uniform() < o.shell_fraction)) return;
  s.shell = true;
  s.wall = o.shell_thickness * s.radius;
  const Eigen::Vector3d n = random_direction(rng);
  if (o.shell_opening > 0) {
    s.cut = true;
    s.cut_normal = n;
    // A plane at height h R cuts the cap (1 - h) / 2 of a sphere's surface away.
    s.cut_offset = (1.0 - 2.0 * o.shell_opening) * s.radius;
  }
}

// Intragranular pores, from the grain's own stream: each inside the outer surface along its
// direction by at least half its radius, none overlapping another (up to 20 tries each).
void make_pores(const SyntheticCtOptions& o, std::uint64_t grain, Shape& s) {
  Rng rng(hash64(static_cast<std::uint64_t>(o.seed), kPoreStream, grain));
  const int count = poisson(rng, o.pores_per_grain);
  for (int k = 0; k < count; ++k) {
    for (int attempt = 0; attempt < 20; ++attempt) {
      const double rp = o.pore_radius * s.radius * std::exp(o.pore_radius_spread * rng.normal());
      const Eigen::Vector3d u = random_direction(rng);
      const double room = s.r(s.lab_to_body * u) - 1.5 * rp;
      const double t = std::cbrt(rng.uniform());
      if (room <= 0) continue;
      const Eigen::Vector3d offset = u * (room * t);
      bool clear = true;
      for (const auto& p : s.pores) clear = clear && (offset - p.offset).norm() >= rp + p.radius;
      if (!clear) continue;
      s.pores.push_back({offset, rp});
      break;
    }
  }
}

}  // namespace

SyntheticCt generate_synthetic_ct(const SyntheticCtOptions& o) {
  o.check();
  const size_t nx = o.size[0], ny = o.size[1], nz = o.size[2];
  Rng rng(static_cast<std::uint64_t>(o.seed));
  const double r_mean = 0.5 * o.mean_diameter / o.voxel_size;
  const ShBasis basis(o.max_degree);
  std::vector<Shape> shapes;
  shapes.reserve(static_cast<size_t>(o.grain_count) + o.dust_count);
  const double d_min = o.min_diameter / o.voxel_size, d_max = o.max_diameter / o.voxel_size;  // voxels
  for (int i = 0; i < o.grain_count; ++i) {
    double r = r_mean * std::exp(o.diameter_spread * rng.normal());
    while ((d_min > 0 && 2 * r < d_min) || (d_max > 0 && 2 * r > d_max))
      r = r_mean * std::exp(o.diameter_spread * rng.normal());
    shapes.push_back(make_shape(o, basis, rng, r));
  }
  const std::array<double, 3> box = {double(nx), double(ny), double(nz)};
  for (auto& s : shapes)
    for (int k = 0; k < 3; ++k) s.centre[k] = rng.uniform(0.0, box[k]);
  std::vector<GrainKind> kinds(shapes.size(), GrainKind::kGrain);
  for (int i = 0; i < o.grain_count; ++i) {
    if (o.shell_fraction > 0) make_shell(o, static_cast<std::uint64_t>(i), shapes[i]);
    if (shapes[i].shell)
      kinds[i] = GrainKind::kShell;
    else if (o.pores_per_grain > 0)
      make_pores(o, static_cast<std::uint64_t>(i), shapes[i]);
  }
  // Dust: log-uniform diameters, shapes and places from the dust stream.
  if (o.dust_count > 0) {
    Rng dust(hash64(static_cast<std::uint64_t>(o.seed), kDustStream));
    const double ln_lo = std::log(0.5 * o.dust_min_diameter / o.voxel_size);
    const double ln_hi = std::log(0.5 * o.dust_max_diameter / o.voxel_size);
    for (int i = 0; i < o.dust_count; ++i) {
      Shape s = make_shape(o, basis, dust, std::exp(dust.uniform(ln_lo, ln_hi)));
      for (int k = 0; k < 3; ++k) s.centre[k] = dust.uniform(0.0, box[k]);
      shapes.push_back(std::move(s));
      kinds.push_back(GrainKind::kDust);
    }
  }
  SyntheticCt out;
  Timer timer;
  out.max_packing_overlap = pack(shapes, box, o.contact_overlap);
  log::debug("packed ", shapes.size(), " grains in ", timer.seconds(), " s");
  if (out.max_packing_overlap > 0.05 + o.contact_overlap)
    log::warn("the box is too small for ", shapes.size(), " grains: the packing keeps overlaps up to ",
              100 * out.max_packing_overlap, "% of the radius sum");

  // Grains overlapping each slice.
  std::vector<std::vector<int>> by_slice(nz);
  for (size_t g = 0; g < shapes.size(); ++g) {
    const double zc = shapes[g].centre.z(), rm = shapes[g].max_radius + 1;
    const long z0 = std::max<long>(0, static_cast<long>(std::floor(zc - rm)));
    const long z1 = std::min<long>(static_cast<long>(nz) - 1, static_cast<long>(std::ceil(zc + rm)));
    for (long z = z0; z <= z1; ++z) by_slice[z].push_back(static_cast<int>(g));
  }

  const int ss = o.supersampling;
  const int nsub = ss * ss * ss;
  Array3<float> intensity(nz, ny, nx);
  out.truth.labels = Array3<std::uint32_t>(nz, ny, nx, 0);
  Progress progress("synthesise", static_cast<std::int64_t>(nz), "slices");
  // Every sub-sample lies within sub_reach of its voxel's centre.
  const double sub_reach = std::sqrt(3.0) * (0.5 - 0.5 / ss) + 1e-9;
  // A grain that may set the sub-samples of a voxel: `inside` when all of them are surely inside
  // it (and none in a void of it).
  struct Candidate {
    std::uint32_t p;
    std::int32_t g;
    bool inside;
  };
  tbb::parallel_for(size_t(0), nz, [&](size_t z) {
    std::vector<float> best_centre(ny * nx, 1.0f);
    std::vector<std::uint32_t> label_centre(ny * nx, 0);
    std::vector<float> best_sub(ny * nx * nsub, 1.0f);
    std::vector<std::int32_t> label_sub(ny * nx * nsub, -1);
    // Pass 1, the voxel centres (the truth labels) and the grains that may claim sub-samples.
    // Voxels and sub-samples that the bounds of r show to be outside a grain are skipped and
    // those surely inside the only grain that reaches them are set without evaluating r: the
    // results are those of evaluating every sub-sample of every voxel near every grain.
    std::vector<std::uint8_t> reaching(ny * nx, 0);  // grains that may claim a sub-sample, up to 2
    std::vector<Candidate> candidates;
    for (int g : by_slice[z]) {
      const Shape& s = shapes[g];
      const bool hollow = s.hollow();
      const double rm = s.max_radius + 1;
      const long y0 = std::max<long>(0, static_cast<long>(std::floor(s.centre.y() - rm)));
      const long y1 = std::min<long>(static_cast<long>(ny) - 1, static_cast<long>(std::ceil(s.centre.y() + rm)));
      const long x0 = std::max<long>(0, static_cast<long>(std::floor(s.centre.x() - rm)));
      const long x1 = std::min<long>(static_cast<long>(nx) - 1, static_cast<long>(std::ceil(s.centre.x() + rm)));
      // Beyond `reach` from the centre neither a voxel centre nor a sub-sample is inside.
      const double reach = s.max_radius * (1 + 1e-9) + sub_reach + 1e-9;
      const double dz = z + 0.5 - s.centre.z();
      for (long y = y0; y <= y1; ++y) {
        const double dy = y + 0.5 - s.centre.y();
        const double w2 = reach * reach - dy * dy - dz * dz;
        if (w2 < 0) continue;
        const double w = std::sqrt(w2);
        const long xa = std::max(x0, static_cast<long>(std::floor(s.centre.x() - w - 0.5)));
        const long xb = std::min(x1, static_cast<long>(std::ceil(s.centre.x() + w - 0.5)));
        for (long x = xa; x <= xb; ++x) {
          const size_t p = static_cast<size_t>(y) * nx + x;
          // Voxel centres at integer + 0.5; rc is ratio(c), written out to keep its direction.
          const Eigen::Vector3d c(x + 0.5, y + 0.5, z + 0.5);
          const Eigen::Vector3d v = c - s.centre;
          const double d = v.norm();
          double rc = 0, theta = 0, phi = 0;
          if (!(d < 1e-12)) {
            const Eigen::Vector3d u = s.lab_to_body * (v / d);
            theta = Shape::polar(u);
            phi = Shape::azimuth(u);
            rc = d / s.r_at(theta, phi);
          }
          if (rc > 1.0 + 1.8 / s.radius) continue;  // far outside: no sub-sample can be inside
          if (rc < best_centre[p] && !(hollow && s.void_at(c, rc))) {
            best_centre[p] = static_cast<float>(rc);
            label_centre[p] = static_cast<std::uint32_t>(g + 1);
          }
          double lo = s.min_radius, hi = s.max_radius;
          if (sub_reach < 0.5 * d) s.bounds(theta, phi, std::asin(sub_reach / d), lo, hi);
          if (d - sub_reach >= hi * (1 + 1e-9)) continue;  // every sub-sample outside
          const bool inside = (d + sub_reach) * (1 + 1e-9) < lo && s.solid_near(v, sub_reach);
          candidates.push_back({static_cast<std::uint32_t>(p), g, inside});
          if (reaching[p] < 2) ++reaching[p];
        }
      }
    }
    // Pass 2, the sub-samples, grain by grain in the same order.
    for (const Candidate& cd : candidates) {
      const size_t p = cd.p;
      const int g = cd.g;
      if (cd.inside && reaching[p] == 1) {
        for (int k = 0; k < nsub; ++k) label_sub[p * nsub + k] = g;
        continue;
      }
      const Shape& s = shapes[g];
      const bool hollow = s.hollow();
      const long y = static_cast<long>(p / nx), x = static_cast<long>(p % nx);
      int k = 0;
      for (int a = 0; a < ss; ++a)
        for (int b = 0; b < ss; ++b)
          for (int e = 0; e < ss; ++e, ++k) {
            const Eigen::Vector3d q(x + (e + 0.5) / ss, y + (b + 0.5) / ss, z + (a + 0.5) / ss);
            const double r = s.ratio(q);
            if (r < best_sub[p * nsub + k] && !(hollow && s.void_at(q, r))) {
              best_sub[p * nsub + k] = static_cast<float>(r);
              label_sub[p * nsub + k] = g;
            }
          }
    }
    float* row = intensity.slice(z);
    std::uint32_t* lab = out.truth.labels.slice(z);
    for (size_t p = 0; p < ny * nx; ++p) {
      double sum = 0;
      for (int k = 0; k < nsub; ++k) {
        const int g = label_sub[p * nsub + k];
        sum += g < 0 ? o.pore_level : o.solid_level * shapes[g].level;
      }
      row[p] = static_cast<float>(sum / nsub);
      lab[p] = label_centre[p];
    }
    progress.advance();
  });
  progress.finish();

  // Point-spread blur: OpenCV in each slice, the same kernel along z.
  if (o.blur > 0) {
    tbb::parallel_for(size_t(0), nz, [&](size_t z) {
      cv::Mat m(static_cast<int>(ny), static_cast<int>(nx), CV_32F, intensity.slice(z));
      cv::GaussianBlur(m, m, cv::Size(0, 0), o.blur, o.blur, cv::BORDER_REFLECT);
    });
    const cv::Mat kernel = cv::getGaussianKernel(2 * static_cast<int>(std::ceil(3 * o.blur)) + 1, o.blur, CV_64F);
    const int half = kernel.rows / 2;
    Array3<float> tmp = intensity;
    tbb::parallel_for(size_t(0), nz, [&](size_t z) {
      for (size_t p = 0; p < ny * nx; ++p) {
        double acc = 0;
        for (int k = -half; k <= half; ++k) {
          long zz = static_cast<long>(z) + k;
          if (zz < 0) zz = -zz - 1;  // reflect, as BORDER_REFLECT
          if (zz >= static_cast<long>(nz)) zz = 2 * static_cast<long>(nz) - zz - 1;
          acc += kernel.at<double>(k + half) * tmp.slice(zz)[p];
        }
        intensity.slice(z)[p] = static_cast<float>(acc);
      }
    });
  }

  // Drift, cupping, noise and quantisation.
  out.image = Array3<std::uint16_t>(nz, ny, nx);
  const double cx = 0.5 * nx, cy = 0.5 * ny, r2max = cx * cx + cy * cy;
  const std::uint64_t noise_seed = hash64(static_cast<std::uint64_t>(o.seed), 0x6e6f697365ull);
  tbb::parallel_for(size_t(0), nz, [&](size_t z) {
    const double drift = 1.0 + o.drift * (nz > 1 ? static_cast<double>(z) / (nz - 1) - 0.5 : 0.0);
    for (size_t y = 0; y < ny; ++y)
      for (size_t x = 0; x < nx; ++x) {
        const double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
        const double cup = 1.0 - o.cupping * (1.0 - (dx * dx + dy * dy) / r2max);
        double v = intensity(z, y, x) * drift * cup + o.noise * hashed_normal(noise_seed, z, y, x);
        v = std::clamp(std::round(v * 65535.0), 0.0, 65535.0);
        out.image(z, y, x) = static_cast<std::uint16_t>(v);
      }
  });

  // Truth.
  timer.restart();
  out.truth.voxel_size = o.voxel_size;
  out.truth.voxel_size_zyx = {o.voxel_size, o.voxel_size, o.voxel_size};
  io::count_labels(out.truth);
  std::set<std::uint32_t> present(out.truth.ids.begin(), out.truth.ids.end());
  for (size_t g = 0; g < shapes.size(); ++g) {
    if (!present.count(static_cast<std::uint32_t>(g + 1))) continue;
    SyntheticGrain sg;
    sg.id = static_cast<std::uint32_t>(g + 1);
    for (int k = 0; k < 3; ++k) sg.centre[k] = shapes[g].centre[k] * o.voxel_size;
    sg.diameter = 2 * shapes[g].radius * o.voxel_size;
    const Eigen::Quaterniond q(shapes[g].lab_to_body.transpose());
    sg.orientation = {q.w(), q.x(), q.y(), q.z()};
    sg.kind = kinds[g];
    sg.pores = static_cast<int>(shapes[g].pores.size());
    for (const auto& p : shapes[g].pores) sg.pore_volume += 4.0 / 3.0 * kPi * std::pow(p.radius * o.voxel_size, 3);
    out.grains.push_back(sg);
    (sg.kind == GrainKind::kShell ? out.shell_count : sg.kind == GrainKind::kDust ? out.dust_count : out.grain_count)++;
    out.pore_count += sg.pores;
    out.pore_volume += sg.pore_volume;
  }
  std::uint64_t solid = 0;
  for (auto c : out.truth.voxel_counts) solid += c;
  out.solid_fraction = static_cast<double>(solid) / static_cast<double>(nx * ny * nz);
  // Contacts: distinct face-adjacent label pairs.
  std::set<std::pair<std::uint32_t, std::uint32_t>> pairs;
  const auto& L = out.truth.labels;
  for (size_t z = 0; z < nz; ++z)
    for (size_t y = 0; y < ny; ++y)
      for (size_t x = 0; x < nx; ++x) {
        const std::uint32_t a = L(z, y, x);
        if (!a) continue;
        const std::uint32_t nb[3] = {x + 1 < nx ? L(z, y, x + 1) : 0u, y + 1 < ny ? L(z, y + 1, x) : 0u,
                                     z + 1 < nz ? L(z + 1, y, x) : 0u};
        for (std::uint32_t b : nb)
          if (b && b != a) pairs.insert({std::min(a, b), std::max(a, b)});
      }
  std::set<std::uint32_t> touching;
  for (auto& p : pairs) {
    touching.insert(p.first);
    touching.insert(p.second);
  }
  out.touching_grains = static_cast<int>(touching.size());
  out.mean_coordination = out.truth.ids.empty() ? 0.0 : 2.0 * pairs.size() / out.truth.ids.size();
  log::debug("truth and contacts in ", timer.seconds(), " s");
  return out;
}

void run_synth_ct(const SyntheticCtOptions& options, io::Context& ctx) {
  SyntheticCt ct = generate_synthetic_ct(options);
  const fs::path out_dir = ctx.output();
  io::AtomicOutput out(out_dir, io::AtomicOutput::Kind::kDirectory);
  const fs::path slices = out.temp_path() / "slices";
  fs::create_directory(slices);
  write_tiff_stack(slices, ct.image);
  h5::FileInfo info = ctx.file_info("", "");
  io::write_labels((out.temp_path() / "truth.h5").string(), ct.truth, info, [&](h5::Group& root) {
    h5::Group g = root.group("grains");
    std::vector<std::array<double, 3>> centre, axes;
    std::vector<std::array<double, 4>> orientation;
    std::vector<double> diameter;
    std::vector<std::int32_t> kind;
    for (const auto& sg : ct.grains) {
      centre.push_back(sg.centre);
      orientation.push_back(sg.orientation);
      diameter.push_back(sg.diameter);
      kind.push_back(static_cast<std::int32_t>(sg.kind));
    }
    g.write("nominal_centre", centre, {"m"});
    g.write("nominal_orientation", orientation);
    g.write("nominal_diameter", diameter, {"m"});
    g.write("kind", kind);  // 0 grain, 1 shell (nominal_diameter: its outer surface), 2 dust
    root.set_attr("solid_fraction", ct.solid_fraction);
    root.set_attr("mean_coordination", ct.mean_coordination);
    root.set_attr("description", "ground truth of a synthetic CT scan made by synth-ct; "
                                 "labels at voxel centres, 0 = pore; grains/kind: 0 grain, 1 shell, 2 dust");
  });
  io::write_text_file(out.temp_path() / "synth_ct.yaml",
                      "# Settings that made this scan: synth-ct -c synth_ct.yaml -o FOLDER reproduces it.\n" +
                          ctx.config().resolved_yaml());
  out.commit();
  log::info("wrote ", out_dir.string(), ": ", ct.truth.ids.size(), " grains in ", options.size[0], "x",
            options.size[1], "x", options.size[2], " voxels, solid fraction ", ct.solid_fraction,
            ", mean coordination ", ct.mean_coordination, ", ", ct.touching_grains, " grains touch another (",
            ct.grain_count, " solid grains, ", ct.shell_count, " shells, ", ct.dust_count, " dust; ", ct.pore_count,
            " intragranular pores)");
}

}  // namespace idem::image
