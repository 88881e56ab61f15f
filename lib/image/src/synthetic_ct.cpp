#include "idem/image/synthetic_ct.hpp"

#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <opencv2/imgproc.hpp>
#include <set>

#include "idem/core/error.hpp"
#include "idem/core/interrupt.hpp"
#include "idem/core/log.hpp"
#include "idem/core/progress.hpp"
#include "idem/core/random.hpp"
#include "idem/core/strings.hpp"
#include "idem/image/tiff_stack.hpp"
#include "idem/io/atomic_output.hpp"
#include "idem/io/tool.hpp"

namespace idem::image {

namespace fs = std::filesystem;
using config::Range;
using config::Spec;

void SyntheticCtOptions::read(config::Section& root) {
  config::Section s = root.section("synth_ct", "synthetic CT scan of a sand pack");
  s.read("seed", seed, {"", Range::at_least(0), "random seed; the same seed gives identical files"});
  s.read("size", size, {"voxels", Range::closed(8, 2048), "image size along x, y, z"});
  s.read("voxel_size", voxel_size, {"m", Range::positive(), "edge of a cubic voxel"});
  s.read("grain_count", grain_count, {"", Range::closed(1, 100000), "grains placed in the box"});
  s.read("mean_diameter", mean_diameter, {"m", Range::positive(), "median equal-volume diameter"});
  s.read("diameter_spread", diameter_spread, {"", Range::closed(0, 1), "standard deviation of ln(d)"});
  s.read("elongation", elongation, {"", Range::open_closed(0.2, 1), "mean b/a"});
  s.read("flatness", flatness, {"", Range::open_closed(0.2, 1), "mean c/b"});
  s.read("axis_ratio_spread", axis_ratio_spread, {"", Range::closed(0, 0.3), "sd of b/a and c/b"});
  s.read("roughness", roughness, {"", Range::closed(0, 0.4), "sd of the log-radius perturbation"});
  s.read("spectral_exponent", spectral_exponent, {"", Range::closed(0, 8), "C_l ~ l^-nu"});
  s.read("max_degree", max_degree, {"", Range::closed(2, 40), "highest spherical-harmonic degree"});
  s.read("contact_overlap", contact_overlap, {"", Range::closed(0, 0.3), "packing overlap, fraction of the radius sum"});
  s.read("pore_level", pore_level, {"", Range::closed(0, 1), "pore intensity, fraction of 65535"});
  s.read("solid_level", solid_level, {"", Range::closed(0, 1), "grain intensity, fraction of 65535"});
  s.read("grain_level_spread", grain_level_spread, {"", Range::closed(0, 0.5), "grain-to-grain intensity sd"});
  s.read("blur", blur, {"voxels", Range::closed(0, 5), "point-spread function sd"});
  s.read("noise", noise, {"", Range::closed(0, 0.5), "noise sd, fraction of 65535"});
  s.read("drift", drift, {"", Range::closed(-0.5, 0.5), "relative intensity change along z"});
  s.read("cupping", cupping, {"", Range::closed(0, 0.5), "relative dip at the axis"});
  s.read("supersampling", supersampling, {"", Range::closed(1, 6), "sub-samples per voxel edge"});
  if (!(solid_level > pore_level)) s.fail("solid_level", "must be above pore_level");
  const double d_vox = mean_diameter / voxel_size;
  if (d_vox < 4) s.fail("mean_diameter", cat("is only ", d_vox, " voxels; at least 4 are needed"));
  if (d_vox > *std::min_element(size.begin(), size.end()))
    s.fail("mean_diameter", cat("(", d_vox, " voxels) is larger than the image"));
}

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

  double r(const Eigen::Vector3d& u_body) const {
    const double theta = std::acos(std::clamp(u_body.z(), -1.0, 1.0));
    double phi = std::atan2(u_body.y(), u_body.x());
    if (phi < 0) phi += 2 * kPi;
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
};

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
  // Uniform random rotation (Shoemake 1992).
  const double u1 = rng.uniform(), u2 = rng.uniform(), u3 = rng.uniform();
  Eigen::Quaterniond q(std::sqrt(u1) * std::cos(2 * kPi * u3), std::sqrt(1 - u1) * std::sin(2 * kPi * u2),
                       std::sqrt(1 - u1) * std::cos(2 * kPi * u2), std::sqrt(u1) * std::sin(2 * kPi * u3));
  q.normalize();
  s.lab_to_body = q.toRotationMatrix().transpose();
  s.level = 1.0 + o.grain_level_spread * rng.normal();
  return s;
}

// Packs equal-volume spheres in the box by growth and pairwise relaxation.
double pack(std::vector<Shape>& shapes, const std::array<double, 3>& box, double overlap, Rng& rng) {
  const size_t n = shapes.size();
  for (auto& s : shapes)
    for (int k = 0; k < 3; ++k) s.centre[k] = rng.uniform(0.0, box[k]);
  auto clamp_in = [&](Shape& s, double scale) {
    for (int k = 0; k < 3; ++k) {
      const double m = std::min(0.9 * s.radius * scale, 0.5 * box[k]);
      s.centre[k] = std::clamp(s.centre[k], m, box[k] - m);
    }
  };
  std::vector<Eigen::Vector3d> shift(n);
  double worst = 0;
  const int stages = 30;
  for (int stage = 1; stage <= stages; ++stage) {
    const double scale = 0.4 + 0.6 * stage / stages;
    for (int iter = 0; iter < 400; ++iter) {
      check_interrupt();
      worst = 0;
      for (auto& v : shift) v.setZero();
      for (size_t i = 0; i < n; ++i) {
        for (size_t j = i + 1; j < n; ++j) {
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

}  // namespace

SyntheticCt generate_synthetic_ct(const SyntheticCtOptions& o) {
  const size_t nx = o.size[0], ny = o.size[1], nz = o.size[2];
  Rng rng(static_cast<std::uint64_t>(o.seed));
  const double r_mean = 0.5 * o.mean_diameter / o.voxel_size;
  const ShBasis basis(o.max_degree);
  std::vector<Shape> shapes;
  shapes.reserve(o.grain_count);
  for (int i = 0; i < o.grain_count; ++i) {
    const double r = r_mean * std::exp(o.diameter_spread * rng.normal());
    shapes.push_back(make_shape(o, basis, rng, r));
  }
  SyntheticCt out;
  out.max_packing_overlap = pack(shapes, {double(nx), double(ny), double(nz)}, o.contact_overlap, rng);
  if (out.max_packing_overlap > 0.05 + o.contact_overlap)
    log::warn("the box is too small for ", o.grain_count, " grains: the packing keeps overlaps up to ",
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
  tbb::parallel_for(size_t(0), nz, [&](size_t z) {
    std::vector<float> best_centre(ny * nx, 1.0f);
    std::vector<std::uint32_t> label_centre(ny * nx, 0);
    std::vector<float> best_sub(ny * nx * nsub, 1.0f);
    std::vector<std::int32_t> label_sub(ny * nx * nsub, -1);
    for (int g : by_slice[z]) {
      const Shape& s = shapes[g];
      const double rm = s.max_radius + 1;
      const long y0 = std::max<long>(0, static_cast<long>(std::floor(s.centre.y() - rm)));
      const long y1 = std::min<long>(static_cast<long>(ny) - 1, static_cast<long>(std::ceil(s.centre.y() + rm)));
      const long x0 = std::max<long>(0, static_cast<long>(std::floor(s.centre.x() - rm)));
      const long x1 = std::min<long>(static_cast<long>(nx) - 1, static_cast<long>(std::ceil(s.centre.x() + rm)));
      for (long y = y0; y <= y1; ++y) {
        for (long x = x0; x <= x1; ++x) {
          const size_t p = static_cast<size_t>(y) * nx + x;
          // Voxel centres at integer + 0.5.
          const Eigen::Vector3d c(x + 0.5, y + 0.5, z + 0.5);
          const double rc = s.ratio(c);
          if (rc > 1.0 + 1.8 / s.radius) continue;  // far outside: no sub-sample can be inside
          if (rc < best_centre[p]) {
            best_centre[p] = static_cast<float>(rc);
            label_centre[p] = static_cast<std::uint32_t>(g + 1);
          }
          int k = 0;
          for (int a = 0; a < ss; ++a)
            for (int b = 0; b < ss; ++b)
              for (int e = 0; e < ss; ++e, ++k) {
                const Eigen::Vector3d q(x + (e + 0.5) / ss, y + (b + 0.5) / ss, z + (a + 0.5) / ss);
                const double r = s.ratio(q);
                if (r < best_sub[p * nsub + k]) {
                  best_sub[p * nsub + k] = static_cast<float>(r);
                  label_sub[p * nsub + k] = g;
                }
              }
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
    out.grains.push_back(sg);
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
    for (const auto& sg : ct.grains) {
      centre.push_back(sg.centre);
      orientation.push_back(sg.orientation);
      diameter.push_back(sg.diameter);
    }
    g.write("nominal_centre", centre, {"m"});
    g.write("nominal_orientation", orientation);
    g.write("nominal_diameter", diameter, {"m"});
    root.set_attr("solid_fraction", ct.solid_fraction);
    root.set_attr("mean_coordination", ct.mean_coordination);
    root.set_attr("description", "ground truth of a synthetic CT scan made by synth-ct; "
                                 "labels at voxel centres, 0 = pore");
  });
  io::write_text_file(out.temp_path() / "synth_ct.yaml",
                      "# Settings that made this scan: synth-ct -c synth_ct.yaml -o FOLDER reproduces it.\n" +
                          ctx.config().resolved_yaml());
  out.commit();
  log::info("wrote ", out_dir.string(), ": ", ct.truth.ids.size(), " grains in ", options.size[0], "x",
            options.size[1], "x", options.size[2], " voxels, solid fraction ", ct.solid_fraction,
            ", mean coordination ", ct.mean_coordination, ", ", ct.touching_grains, " grains touch another");
}

}  // namespace idem::image
