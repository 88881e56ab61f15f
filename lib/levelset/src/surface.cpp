#include "idem/levelset/surface.hpp"

#include <Eigen/Geometry>

namespace idem::levelset {

namespace {

// Corner c of a cell is (c & 1, (c >> 1) & 1, (c >> 2) & 1); the six tetrahedra share 0-7.
constexpr int kTets[6][4] = {{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7}, {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}};

inline Eigen::Vector3d cross_point(const Eigen::Vector3d& a, double fa, const Eigen::Vector3d& b, double fb) {
  const double t = fa / (fa - fb);
  return a + t * (b - a);
}

void polygonise(const Eigen::Vector3d* p, const double* f, std::vector<Triangle>& out) {
  int in[4], ni = 0, outv[4], no = 0;
  for (int v = 0; v < 4; ++v) (f[v] < 0 ? in[ni++] : outv[no++]) = v;
  if (ni == 0 || ni == 4) return;
  if (ni == 1 || ni == 3) {
    const int lone = ni == 1 ? in[0] : outv[0];
    const int* others = ni == 1 ? outv : in;
    Triangle t;
    for (int e = 0; e < 3; ++e) t[e] = cross_point(p[lone], f[lone], p[others[e]], f[others[e]]);
    out.push_back(t);
    return;
  }
  // Two inside (a, b), two outside (c, d): the quad a-c, a-d, b-d, b-c.
  const int a = in[0], b = in[1], c = outv[0], d = outv[1];
  const Eigen::Vector3d ac = cross_point(p[a], f[a], p[c], f[c]), ad = cross_point(p[a], f[a], p[d], f[d]);
  const Eigen::Vector3d bd = cross_point(p[b], f[b], p[d], f[d]), bc = cross_point(p[b], f[b], p[c], f[c]);
  out.push_back({ac, ad, bd});
  out.push_back({ac, bd, bc});
}

}  // namespace

std::vector<Triangle> zero_level_triangles(const SampledField& field) {
  std::vector<Triangle> out;
  const int nx = field.dims[0], ny = field.dims[1], nz = field.dims[2];
  Eigen::Vector3d p[8];
  double f[8];
  for (int k = 0; k + 1 < nz; ++k)
    for (int j = 0; j + 1 < ny; ++j)
      for (int i = 0; i + 1 < nx; ++i) {
        bool neg = false, pos = false;
        for (int c = 0; c < 8; ++c) {
          f[c] = field.at(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
          (f[c] < 0 ? neg : pos) = true;
        }
        if (!neg || !pos) continue;
        for (int c = 0; c < 8; ++c) p[c] = field.node(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
        for (const auto& tet : kTets) {
          const Eigen::Vector3d tp[4] = {p[tet[0]], p[tet[1]], p[tet[2]], p[tet[3]]};
          const double tf[4] = {f[tet[0]], f[tet[1]], f[tet[2]], f[tet[3]]};
          polygonise(tp, tf, out);
        }
      }
  return out;
}

double triangle_area(const Triangle& t) { return 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).norm(); }

double total_area(const std::vector<Triangle>& triangles) {
  double a = 0;
  for (const auto& t : triangles) a += triangle_area(t);
  return a;
}

}  // namespace idem::levelset
