#include "idem/levelset/grain_shape.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "idem/core/check.hpp"
#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"
#include "idem/image/edt.hpp"
#include "idem/levelset/field.hpp"
#include "idem/levelset/mass_properties.hpp"
#include "idem/levelset/redistance.hpp"
#include "idem/levelset/smoothing.hpp"
#include "idem/levelset/surface.hpp"

namespace idem::levelset {

namespace {
constexpr double kPi = 3.14159265358979323846;

// Step 8's nodes: the count for `spacing` on `area`, placed among dense samples of `tris` (kept
// in `samples` for the morphology). NumericalError naming `where` when too few samples converge.
SurfaceNodes nodes_for_spacing(const Grid& phi, const std::vector<Triangle>& tris, double area, double spacing,
                               std::uint64_t seed, const NodeOptions& options, const char* where,
                               std::vector<Eigen::Vector3d>& samples) {
  const size_t nodes = node_count_for_spacing(area, spacing);
  samples = sample_surface(phi, tris, nodes * static_cast<size_t>(options.samples_per_node), seed, options);
  if (samples.size() < nodes) throw NumericalError(cat(where, ": too few surface samples converged onto phi = 0"));
  return place_nodes(phi, samples, nodes, tris, options);
}

// Calls fn(i, j, k, value) for every node of a field.
template <class F>
void for_each_node(const SampledField& f, F&& fn) {
  for (int k = 0; k < f.dims[2]; ++k)
    for (int j = 0; j < f.dims[1]; ++j)
      for (int i = 0; i < f.dims[0]; ++i) fn(i, j, k, f.at(i, j, k));
}

}  // namespace

const config::OptionTable<ShapeOptions>& ShapeOptions::options() {
  using config::Range;
  using O = ShapeOptions;
  static const config::OptionTable<O> table{{
      {"smoothing", &O::smoothing, {"voxels", Range::closed(0, 5), "Gaussian sigma of the signed distance"}},
      {"redistance", &O::redistance,
       {"", {}, "replace the smoothed phi by the exact distance to its zero level (|grad phi| = 1)"}},
      {"node_spacing", &O::node_spacing,
       {"d", Range::open_closed(0, 1), "surface node spacing, fraction of the equivalent diameter"}},
      {"node_spacing_length", &O::node_spacing_length, {"m", Range::non_negative(), "node spacing; > 0 overrides node_spacing"}},
      {"heaviside_width", &O::heaviside_width,
       {"voxels", Range::closed(0.5, 4), "half-width epsilon of the smoothed Heaviside"}},
      {"second_order_mass", &O::second_order_mass, {"", {}, "remove the O(epsilon^2) bias of the Heaviside integrals"}},
      {"preserve_volume", &O::preserve_volume, {"", {}, "shift phi so that each grain keeps its voxel volume"}},
      {"target_volume", &O::target_volume, {"m^3", Range::non_negative(), "the volume to preserve; 0: the mask's"}},
      {"band", &O::band, {"voxels", Range::closed(1, 20), "narrow-band half-width (grid margin, band stored in grains.vdb)"}},
      {"max_voxels_per_diameter", &O::max_voxels_per_diameter,
       {"voxels", Range::closed(8, 1000).or_value(0),
        "grains larger than this many voxels across are resampled to it before their level set is built; 0: never"}},
      {"curvature_scale", &O::curvature_scale,
       {"r_in", Range::closed(0, 1),
        "smoothing under which roundness curvatures are measured, fraction of the inscribed radius"}},
      {"corner_margin", &O::corner_margin,
       {"", Range::closed(0, 0.5), "roundness corners: curvature radius below (1 - margin) x the inscribed radius"}},
      {"samples_per_node", &O::nodes, &NodeOptions::samples_per_node, {"", Range::closed(8, 1000), "dense surface samples per node"}},
      {"relax_iterations", &O::nodes, &NodeOptions::relax_iterations, {"", Range::closed(0, 100), "node repulsion sweeps"}},
      {"newton_steps", &O::nodes, &NodeOptions::newton_steps, {"", Range::closed(1, 50), "Newton steps per projection"}},
  }};
  return table;
}

void ShapeOptions::check() const { options().check(*this, "shape"); }

namespace {

// build_shape on a grid whose smallest voxel edge is 1 (voxel units): every length below is in
// voxels, so the result does not depend on the physical voxel size.
// `exact` (optional): the shape's exact signed distance at a point of the mask frame (voxel
// units); when given it replaces the EDT, the smoothing and the re-distancing (steps 2-3), so a
// primitive keeps its nominal surface (the mask then only sets the crop).
using DistanceFn = std::function<double(const Eigen::Vector3d&)>;
GrainShape build_shape_voxels(const Array3<std::uint8_t>& mask, const std::array<double, 3>& s, const ShapeOptions& opt,
                              const Eigen::Vector3d& mask_origin, const DistanceFn* exact = nullptr) {
  // 1. Bounding box and padding.
  long lo[3] = {std::numeric_limits<long>::max(), std::numeric_limits<long>::max(), std::numeric_limits<long>::max()};
  long hi[3] = {-1, -1, -1};
  std::uint64_t count = 0;
  for (size_t z = 0; z < mask.nz(); ++z)
    for (size_t y = 0; y < mask.ny(); ++y) {
      const std::uint8_t* row = mask.data() + mask.index(z, y, 0);
      for (size_t x = 0; x < mask.nx(); ++x)
        if (row[x]) {
          ++count;
          const long c[3] = {static_cast<long>(z), static_cast<long>(y), static_cast<long>(x)};
          for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], c[a]);
            hi[a] = std::max(hi[a], c[a]);
          }
        }
    }
  if (count == 0) throw NumericalError("build_shape: the mask is empty");
  const double hmin = std::min({s[0], s[1], s[2]}), hmax = std::max({s[0], s[1], s[2]});
  const double sigma = opt.smoothing * hmin;
  // The curvature scale is a fraction of the inscribed radius, which is at most half the
  // smallest extent: pad so that its kernel stays (to 3σ) inside the crop as well.
  double half_extent = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) half_extent = std::min(half_extent, 0.5 * (hi[a] - lo[a] + 1) * s[a]);
  const double min_curvature_sigma = 1.5 * hmin;
  const double max_curvature_sigma = std::max(min_curvature_sigma, opt.curvature_scale * half_extent);
  const std::array<int, 3> pad =
      smoothing_padding(s, std::max(sigma, 0.75 * max_curvature_sigma), (opt.band + 2) * hmin);
  const size_t n[3] = {static_cast<size_t>(hi[0] - lo[0] + 1 + 2 * pad[0]),
                       static_cast<size_t>(hi[1] - lo[1] + 1 + 2 * pad[1]),
                       static_cast<size_t>(hi[2] - lo[2] + 1 + 2 * pad[2])};
  Array3<std::uint8_t> crop(n[0], n[1], n[2], 0);
  for (long z = lo[0]; z <= hi[0]; ++z)
    for (long y = lo[1]; y <= hi[1]; ++y)
      for (long x = lo[2]; x <= hi[2]; ++x)
        crop(z - lo[0] + pad[0], y - lo[1] + pad[1], x - lo[2] + pad[2]) = mask(z, y, x) ? 1 : 0;
  const Eigen::Vector3d crop_origin =
      mask_origin + Eigen::Vector3d((lo[2] - pad[2] + 0.5) * s[2], (lo[1] - pad[1] + 0.5) * s[1],
                                    (lo[0] - pad[0] + 0.5) * s[0]);
  GrainShape out;
  out.mask_volume = static_cast<double>(count) * s[0] * s[1] * s[2];
  const double target = opt.target_volume > 0 ? opt.target_volume : out.mask_volume;

  // 2-3. Signed distance, smoothed.
  Array3<float> phi;
  Array3<float> phi_edt;
  if (exact) {
    phi = Array3<float>(n[0], n[1], n[2]);
    for (size_t z = 0; z < n[0]; ++z)
      for (size_t y = 0; y < n[1]; ++y)
        for (size_t x = 0; x < n[2]; ++x)
          phi(z, y, x) = static_cast<float>((*exact)(crop_origin + Eigen::Vector3d(x * s[2], y * s[1], z * s[0])));
    // The roundness measures curvature on a field smoothed as a scanned grain's is.
    phi_edt = phi;
    gaussian_smooth(phi_edt, s, sigma);
  } else {
    phi = image::signed_distance(crop, s);
    gaussian_smooth(phi, s, sigma);
    // The roundness's curvatures are measured on the smoothed EDT (phi_edt): its level surfaces
    // are as smooth as the Gaussian made them, while the distance to the zero level's triangle
    // mesh has the mesh's facets in its curvature (a level-set sphere at 20 voxels per diameter
    // then shows spurious corners: roundness 0.95 instead of 1.00). Both have the same zero level.
    phi_edt = phi;
    if (opt.redistance && hmax - hmin <= 1e-9 * hmax) redistance(phi, hmin, opt.band + 2);
  }
  const SampledField lab = field_of(phi, s, crop_origin);

  // 4. Principal frame from the lab grid.
  const double eps_lab = opt.heaviside_width * hmax;
  MassProperties mp0 = mass_properties(lab, eps_lab, opt.second_order_mass);
  if (!(mp0.volume > 0.05 * out.mask_volume)) {
    if (!opt.preserve_volume)
      throw NumericalError(cat("build_shape: the grain (", count, " voxels) all but vanishes after smoothing with sigma ",
                               opt.smoothing, " voxels; use less smoothing"));
    const double c = volume_preserving_shift(lab, eps_lab, target, 4 * sigma + 4 * hmax, opt.second_order_mass);
    mp0 = mass_properties(lab, eps_lab, opt.second_order_mass, c);
  }
  const PrincipalFrame pf = principal_frame(mp0.inertia);
  const Eigen::Matrix3d R = pf.rotation;
  const Eigen::Vector3d c0 = mp0.centroid;

  // 5. Body grid covering φ < (band + 1) spacings, φ resampled trilinearly.
  const double h = hmin;
  const double reach = (opt.band + 1) * h;
  Eigen::Vector3d bmin = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d bmax = -bmin;
  for_each_node(lab, [&](int i, int j, int k, float v) {
    if (v >= reach) return;
    const Eigen::Vector3d xb = R.transpose() * (lab.node(i, j, k) - c0);
    bmin = bmin.cwiseMin(xb);
    bmax = bmax.cwiseMax(xb);
  });
  if (!(bmin.x() <= bmax.x())) throw NumericalError("build_shape: no level-set values near the surface");
  Eigen::Vector3d origin;
  std::array<int, 3> dims;
  for (int a = 0; a < 3; ++a) {
    const double first = std::floor(bmin[a] / h) - 1;
    origin[a] = first * h;
    dims[a] = std::max(2, static_cast<int>(std::ceil(bmax[a] / h) + 1 - first) + 1);
  }
  std::vector<float> values(static_cast<size_t>(dims[0]) * dims[1] * dims[2]);
  {
    size_t m = 0;
    for (int k = 0; k < dims[2]; ++k)
      for (int j = 0; j < dims[1]; ++j)
        for (int i = 0; i < dims[0]; ++i, ++m) {
          const Eigen::Vector3d xb = origin + h * Eigen::Vector3d(i, j, k);
          values[m] = static_cast<float>(trilinear(lab, c0 + R * xb));
        }
  }

  // 6. Volume preservation on the body grid.
  const double eps = opt.heaviside_width * h;
  {
    Grid tmp(origin, h, dims, std::move(values));
    if (opt.preserve_volume) {
      const double c = volume_preserving_shift(field_of(tmp), eps, target, 4 * sigma + 4 * h,
                                               opt.second_order_mass);
      out.volume_shift = c;
      values = tmp.release_values();
      for (float& v : values) v = static_cast<float>(v + c);
      tmp = Grid(origin, h, dims, std::move(values));
    }
    values = tmp.release_values();
  }
  // 7. Mass properties on the body grid; the residual centre offset goes into the origin.
  Grid body0(origin, h, dims, std::move(values));
  const MassProperties mp = mass_properties(field_of(body0), eps, opt.second_order_mass);
  if (!(mp.volume > 0)) throw NumericalError("build_shape: the level set encloses no volume");
  out.phi = Grid(origin - mp.centroid, h, dims, body0.release_values(), opt.band * h);
  out.volume = mp.volume;
  out.centroid = c0 + R * mp.centroid;
  out.principal_inertia = mp.inertia.diagonal();
  double off = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      if (a != b) off = std::max(off, std::abs(mp.inertia(a, b)));
  out.residual_product_of_inertia = off / mp.inertia.trace();
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1;
  out.orientation = q;
  out.axes = equivalent_ellipsoid(out.principal_inertia, out.volume);
  out.equivalent_diameter = std::cbrt(6 * out.volume / kPi);
  check_finite(out.volume, "volume", "build_shape");
  check_finite(out.principal_inertia.sum(), "inertia", "build_shape");

  // 8. Nodes and morphology.
  out.node_spacing = opt.node_spacing_length > 0 ? opt.node_spacing_length : opt.node_spacing * out.equivalent_diameter;
  const SampledField bf = field_of(out.phi);
  const std::vector<Triangle> tris = zero_level_triangles(bf);
  const double area = total_area(tris);
  if (!(area > 0)) throw NumericalError("build_shape: the level set has no zero surface");
  std::vector<Eigen::Vector3d> samples;
  out.nodes = nodes_for_spacing(out.phi, tris, area, out.node_spacing, opt.seed, opt.nodes, "build_shape", samples);
  Morphology& mo = out.morphology;
  mo.surface_area = area;
  mo.sphericity_krumbein = krumbein_sphericity(out.axes);
  mo.sphericity_wadell = wadell_sphericity(out.volume, area);
  mo.inscribed_radius = inscribed_radius(out.phi, samples, &mo.inscribed_centre);
  // Curvatures on the scan's own grid (the lab field), at the samples placed there.
  std::vector<Eigen::Vector3d> lab_points(samples.size());
  const Eigen::Matrix3d Rf = out.orientation.toRotationMatrix();
  for (size_t p = 0; p < samples.size(); ++p) lab_points[p] = out.centroid + Rf * samples[p];
  std::vector<double> kappa1;
  const double sigma_c =
      std::min(max_curvature_sigma, std::max(min_curvature_sigma, opt.curvature_scale * mo.inscribed_radius));
  if (sigma_c > sigma) {
    // Gaussians compose: smoothing σ then sqrt(σc² − σ²) is smoothing σc.
    Array3<float> coarse = phi_edt;
    gaussian_smooth(coarse, s, std::sqrt(sigma_c * sigma_c - sigma * sigma));
    kappa1 = max_curvatures(field_of(coarse, s, crop_origin), lab_points);
  } else {
    kappa1 = max_curvatures(field_of(phi_edt, s, crop_origin), lab_points);
  }
  const double link = 2 * std::sqrt(area / static_cast<double>(samples.size()));
  Roundness r = wadell_roundness(samples, kappa1, link, mo.inscribed_radius, opt.corner_margin);
  mo.roundness_wadell = r.value;
  mo.corner_count = r.corners;
  out.curvature.points = samples;
  out.curvature.kappa = std::move(r.kappa);
  out.curvature.corner_of = std::move(r.corner_of);
  out.curvature.corners = r.corners;
  return out;
}

// The mask box-filtered onto cubic voxels of edge `H` (in the mask's voxel units, H > 1): each
// fine voxel goes to the coarse voxel that holds its centre, and a coarse voxel is inside when
// at least half of the fine voxels it holds are. Coarse voxel (Z, Y, X) is centred at
// ((X + ½)H, (Y + ½)H, (Z + ½)H) from the mask's corner, as the fine voxels are.
Array3<std::uint8_t> resample_mask(const Array3<std::uint8_t>& mask, const std::array<double, 3>& s, double H) {
  const size_t n[3] = {mask.nz(), mask.ny(), mask.nx()};
  std::array<std::vector<int>, 3> to;        // fine index -> coarse index, per axis (z, y, x)
  std::array<std::vector<double>, 3> per;    // fine voxels per coarse index, per axis
  size_t m[3];
  for (int a = 0; a < 3; ++a) {
    m[a] = std::max<size_t>(1, static_cast<size_t>(std::ceil(n[a] * s[a] / H)));
    to[a].resize(n[a]);
    per[a].assign(m[a], 0);
    for (size_t i = 0; i < n[a]; ++i) {
      to[a][i] = std::min(static_cast<int>(m[a]) - 1, static_cast<int>(std::floor((i + 0.5) * s[a] / H)));
      per[a][to[a][i]] += 1;
    }
  }
  std::vector<std::uint32_t> count(m[0] * m[1] * m[2], 0);
  for (size_t z = 0; z < n[0]; ++z)
    for (size_t y = 0; y < n[1]; ++y) {
      const std::uint8_t* row = mask.data() + mask.index(z, y, 0);
      std::uint32_t* out = count.data() + (static_cast<size_t>(to[0][z]) * m[1] + to[1][y]) * m[2];
      for (size_t x = 0; x < n[2]; ++x)
        if (row[x]) ++out[to[2][x]];
    }
  Array3<std::uint8_t> coarse(m[0], m[1], m[2], 0);
  for (size_t Z = 0; Z < m[0]; ++Z)
    for (size_t Y = 0; Y < m[1]; ++Y)
      for (size_t X = 0; X < m[2]; ++X) {
        const double cells = per[0][Z] * per[1][Y] * per[2][X];
        coarse(Z, Y, X) = cells > 0 && 2.0 * count[(Z * m[1] + Y) * m[2] + X] >= cells ? 1 : 0;
      }
  return coarse;
}

}  // namespace

void replace_nodes(GrainShape& g, double spacing, std::uint64_t seed, const NodeOptions& options) {
  if (!(spacing > 0) || !std::isfinite(spacing)) throw NumericalError(cat("replace_nodes: spacing ", spacing, " must be > 0"));
  const std::vector<Triangle> tris = zero_level_triangles(field_of(g.phi));
  const double area = total_area(tris);
  if (!(area > 0)) throw NumericalError("replace_nodes: the level set has no zero surface");
  std::vector<Eigen::Vector3d> samples;
  g.nodes = nodes_for_spacing(g.phi, tris, area, spacing, seed, options, "replace_nodes", samples);
  g.node_spacing = spacing;
}

GrainShape scale_shape(const GrainShape& g, double f) {
  if (!(f > 0) || !std::isfinite(f)) throw NumericalError(cat("scale_shape: factor ", f, " must be > 0"));
  GrainShape s = g;
  std::vector<float> v = g.phi.values();
  for (float& x : v) x = static_cast<float>(x * f);
  if (!g.phi.empty())
    s.phi = Grid(g.phi.origin() * f, g.phi.spacing() * f, g.phi.dims(), std::move(v), g.phi.band() * f);
  for (auto& p : s.nodes.position) p *= f;
  for (auto& a : s.nodes.area) a *= f * f;
  s.volume = g.volume * f * f * f;
  s.mask_volume = g.mask_volume * f * f * f;
  s.volume_shift = g.volume_shift * f;
  s.centroid = g.centroid * f;
  s.principal_inertia = g.principal_inertia * std::pow(f, 5);
  s.axes = g.axes * f;
  s.equivalent_diameter = g.equivalent_diameter * f;
  s.node_spacing = g.node_spacing * f;
  s.morphology.surface_area *= f * f;
  s.morphology.inscribed_radius *= f;
  s.morphology.inscribed_centre *= f;
  for (auto& p : s.curvature.points) p *= f;
  for (auto& k : s.curvature.kappa) k /= f;
  return s;
}

double mask_voxels_per_diameter(std::uint64_t voxels, const std::array<double, 3>& s) {
  const double hmin = std::min({s[0], s[1], s[2]});
  return std::cbrt(6.0 * static_cast<double>(voxels) * (s[0] / hmin) * (s[1] / hmin) * (s[2] / hmin) / kPi);
}

GrainShape build_shape_in_voxels(const Array3<std::uint8_t>& mask, const std::array<double, 3>& s,
                                 const ShapeOptions& opt, const Eigen::Vector3d& origin) {
  opt.check();
  if (!(s[0] > 0 && s[1] > 0 && s[2] > 0) || !std::isfinite(s[0] * s[1] * s[2]))
    throw SchemaError(cat("voxel size must be > 0 along z, y, x; got ", s[0], ", ", s[1], ", ", s[2]));
  std::uint64_t count = 0;
  for (size_t i = 0; i < mask.size(); ++i) count += mask.data()[i] != 0;
  if (count == 0) throw NumericalError("build_shape: the mask is empty");
  // Every grid algorithm runs in voxel units of the grid it works on; the physical scale (the
  // smallest voxel edge, or the resampled edge) is applied once, at the end. What enters in
  // voxel units (the voxel-edge ratios, the mask's volume in voxels, the origin) is exact, so the
  // same mask at any voxel size gives the same numbers before that one multiplication.
  const double hmin = std::min({s[0], s[1], s[2]});
  const std::array<double, 3> sv = {s[0] / hmin, s[1] / hmin, s[2] / hmin};
  const double vpd = mask_voxels_per_diameter(count, s);
  const double target = opt.target_volume > 0 ? opt.target_volume / (hmin * hmin * hmin)
                                               : static_cast<double>(count) * sv[0] * sv[1] * sv[2];
  const double spacing_length = opt.node_spacing_length / hmin;
  ShapeOptions o = opt;
  GrainShape out;
  if (opt.max_voxels_per_diameter > 0 && vpd > opt.max_voxels_per_diameter) {
    // 0. Resolution control: a large grain is box-filtered onto cubic voxels that give it
    // max_voxels_per_diameter across, so its cost is bounded; its volume stays the fine mask's.
    const double H = vpd / opt.max_voxels_per_diameter;  // coarse voxel edge, in units of hmin
    const Array3<std::uint8_t> coarse = resample_mask(mask, sv, H);
    o.target_volume = target / (H * H * H);
    o.node_spacing_length = spacing_length / H;
    out = scale_shape(build_shape_voxels(coarse, {1.0, 1.0, 1.0}, o, origin / H), H * hmin);
    out.resample_factor = H;
  } else {
    o.target_volume = target;
    o.node_spacing_length = spacing_length;
    out = scale_shape(build_shape_voxels(mask, sv, o, origin), hmin);
    out.resample_factor = 1;
  }
  out.mask_volume = static_cast<double>(count) * s[0] * s[1] * s[2];
  out.mask_voxels_per_diameter = vpd;
  return out;
}

GrainShape build_shape(const Array3<std::uint8_t>& mask, const std::array<double, 3>& s, const ShapeOptions& opt,
                       const Eigen::Vector3d& mask_origin) {
  const double hmin = std::min({s[0], s[1], s[2]});
  if (!(hmin > 0)) throw SchemaError(cat("voxel size must be > 0 along z, y, x; got ", s[0], ", ", s[1], ", ", s[2]));
  return build_shape_in_voxels(mask, s, opt, mask_origin / hmin);
}

namespace {

// A raster of n voxels of size h along each axis around the origin; inside(x) decides each voxel
// from its centre. Returns the mask and sets `origin` so that the raster is centred on 0.
template <class Inside>
Array3<std::uint8_t> rasterize(const Eigen::Vector3d& half_size, double h, const Eigen::Vector3d& offset,
                               Inside&& inside, Eigen::Vector3d& mask_origin) {
  int n[3];
  for (int a = 0; a < 3; ++a) n[a] = static_cast<int>(std::ceil(2 * half_size[a] / h)) + 2;
  Array3<std::uint8_t> m(n[2], n[1], n[0], 0);
  const Eigen::Vector3d centre(0.5 * n[0] * h, 0.5 * n[1] * h, 0.5 * n[2] * h);
  for (int z = 0; z < n[2]; ++z)
    for (int y = 0; y < n[1]; ++y)
      for (int x = 0; x < n[0]; ++x) {
        const Eigen::Vector3d p = Eigen::Vector3d((x + 0.5) * h, (y + 0.5) * h, (z + 0.5) * h) - centre - offset;
        m(z, y, x) = inside(p) ? 1 : 0;
      }
  mask_origin = -centre;
  return m;
}

GrainShape make_primitive(double d_eq, double volume, double vpd, double node_spacing, ShapeOptions options,
                          const Eigen::Vector3d& half_size, const std::function<bool(const Eigen::Vector3d&)>& inside,
                          const char* what, const DistanceFn& distance = {}) {
  if (!(vpd >= 4 && vpd <= 1000))
    throw ConfigError(cat(what, ": voxels_per_diameter = ", vpd, " is out of range (allowed: [4, 1000])"));
  if (!(d_eq > 0)) throw ConfigError(cat(what, ": size must be > 0"));
  if (node_spacing > 0) options.node_spacing_length = node_spacing;
  options.target_volume = volume;
  const double h = d_eq / vpd;
  Eigen::Vector3d mask_origin;
  const Array3<std::uint8_t> m = rasterize(half_size, h, Eigen::Vector3d::Zero(), inside, mask_origin);
  options.check();
  if (!distance) return build_shape(m, {h, h, h}, options, mask_origin);
  // The exact distance, in voxel units: the primitive keeps its nominal surface (no smoothing
  // shrinkage, no volume shift of flat faces), and target_volume only corrects the Heaviside.
  options.target_volume /= h * h * h;
  options.node_spacing_length /= h;
  const DistanceFn in_voxels = [&](const Eigen::Vector3d& q) { return distance(q * h) / h; };
  GrainShape g = scale_shape(build_shape_voxels(m, {1.0, 1.0, 1.0}, options, mask_origin / h, &in_voxels), h);
  std::uint64_t count = 0;
  for (size_t i = 0; i < m.size(); ++i) count += m.data()[i] != 0;
  g.mask_volume = static_cast<double>(count) * h * h * h;
  g.mask_voxels_per_diameter = vpd;
  return g;
}

}  // namespace

GrainShape make_sphere(double radius, double vpd, double node_spacing, ShapeOptions options) {
  if (!(radius > 0)) throw ConfigError(cat("sphere: radius must be > 0, got ", radius));
  const double r2 = radius * radius;
  return make_primitive(2 * radius, 4.0 / 3.0 * kPi * r2 * radius, vpd, node_spacing, options, Eigen::Vector3d::Constant(radius),
                        [r2](const Eigen::Vector3d& p) { return p.squaredNorm() < r2; }, "sphere",
                        [radius](const Eigen::Vector3d& p) { return p.norm() - radius; });
}

GrainShape make_ellipsoid(const Eigen::Vector3d& e, double vpd, double node_spacing, ShapeOptions options) {
  if (!(e.minCoeff() > 0)) throw ConfigError("ellipsoid: semi_axes must be > 0");
  const Eigen::Vector3d inv = e.cwiseInverse();
  return make_primitive(2 * std::cbrt(e.prod()), 4.0 / 3.0 * kPi * e.prod(), vpd, node_spacing, options, e,
                        [inv](const Eigen::Vector3d& p) { return p.cwiseProduct(inv).squaredNorm() < 1; },
                        "ellipsoid");
}

GrainShape make_box(const Eigen::Vector3d& e, double vpd, double node_spacing, ShapeOptions options) {
  if (!(e.minCoeff() > 0)) throw ConfigError("box: half_extents must be > 0");
  const double d_eq = std::cbrt(6 * 8 * e.prod() / kPi);
  // The exact distance to a box: outside, the length of the excess over the half-extents; inside,
  // minus the distance to the nearest face.
  return make_primitive(d_eq, 8 * e.prod(), vpd, node_spacing, options, e,
                        [e](const Eigen::Vector3d& p) { return (p.cwiseAbs().array() < e.array()).all(); }, "box",
                        [e](const Eigen::Vector3d& p) {
                          const Eigen::Vector3d q = p.cwiseAbs() - e;
                          return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
                        });
}

Array3<std::uint8_t> rasterize_ellipsoid(const Eigen::Vector3d& e, const Eigen::Matrix3d& R, double h,
                                         const Eigen::Vector3d& offset) {
  Eigen::Vector3d half;
  for (int i = 0; i < 3; ++i) half[i] = R.row(i).cwiseProduct(e.transpose()).norm();
  const Eigen::Vector3d inv = e.cwiseInverse();
  Eigen::Vector3d mask_origin;
  return rasterize(half + offset.cwiseAbs(), h, offset,
                   [&](const Eigen::Vector3d& p) { return (R.transpose() * p).cwiseProduct(inv).squaredNorm() < 1; },
                   mask_origin);
}

}  // namespace idem::levelset
