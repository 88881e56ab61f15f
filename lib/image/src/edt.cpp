#include "idem/image/edt.hpp"

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace idem::image {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Workspace for one line: the lower envelope of parabolas w²(q - v)² + f(v).
struct Envelope {
  std::vector<int> v;
  std::vector<double> z, fv;
  void reserve(size_t n) {
    v.resize(n);
    z.resize(n + 1);
    fv.resize(n);
  }
};

// In place: d[q] = min_p (w²(q - p)² + f[p]) over p with finite f. All +inf stays +inf.
void transform_line(float* d, int n, double w2, Envelope& e) {
  int k = -1;
  for (int q = 0; q < n; ++q) {
    const float fq = d[q];
    if (!(fq < kInf)) continue;
    const double f = fq;
    if (k < 0) {
      k = 0;
      e.v[0] = q;
      e.fv[0] = f;
      e.z[0] = -std::numeric_limits<double>::infinity();
      e.z[1] = std::numeric_limits<double>::infinity();
      continue;
    }
    double s;
    while (true) {
      const int p = e.v[k];
      // Intersection of the parabolas rooted at p and q.
      s = ((f + w2 * q * q) - (e.fv[k] + w2 * static_cast<double>(p) * p)) / (2.0 * w2 * (q - p));
      if (s <= e.z[k] && k > 0) {
        --k;
        continue;
      }
      break;
    }
    if (s <= e.z[k]) {  // k == 0 and the new parabola dominates the first one entirely
      e.v[0] = q;
      e.fv[0] = f;
      e.z[0] = -std::numeric_limits<double>::infinity();
      e.z[1] = std::numeric_limits<double>::infinity();
      continue;
    }
    ++k;
    e.v[k] = q;
    e.fv[k] = f;
    e.z[k] = s;
    e.z[k + 1] = std::numeric_limits<double>::infinity();
  }
  if (k < 0) return;  // no feature on this line: all +inf
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (e.z[j + 1] < q) ++j;
    const double dq = q - e.v[j];
    d[q] = static_cast<float>(w2 * dq * dq + e.fv[j]);
  }
}

// Transforms along y (axis 1) or z (axis 0) by gathering tiles of columns into contiguous
// buffers, so that strided memory is read a cache line at a time.
void transform_strided(Array3<float>& a, int axis, double w2) {
  const size_t nz = a.nz(), ny = a.ny(), nx = a.nx();
  constexpr size_t kTile = 16;
  const size_t n = axis == 0 ? nz : ny;
  const size_t outer = axis == 0 ? ny : nz;  // the other non-x axis
  tbb::parallel_for(tbb::blocked_range2d<size_t>(0, outer, 1, 0, nx, kTile), [&](const auto& r) {
    std::vector<float> buf(n * kTile);
    std::vector<float> line(n);
    Envelope e;
    e.reserve(n);
    for (size_t o = r.rows().begin(); o < r.rows().end(); ++o) {
      for (size_t x0 = r.cols().begin(); x0 < r.cols().end(); x0 += kTile) {
        const size_t w = std::min(kTile, r.cols().end() - x0);
        for (size_t i = 0; i < n; ++i) {
          const float* src = axis == 0 ? &a(i, o, x0) : &a(o, i, x0);
          std::copy(src, src + w, &buf[i * kTile]);
        }
        for (size_t c = 0; c < w; ++c) {
          for (size_t i = 0; i < n; ++i) line[i] = buf[i * kTile + c];
          transform_line(line.data(), static_cast<int>(n), w2, e);
          for (size_t i = 0; i < n; ++i) buf[i * kTile + c] = line[i];
        }
        for (size_t i = 0; i < n; ++i) {
          float* dst = axis == 0 ? &a(i, o, x0) : &a(o, i, x0);
          std::copy(&buf[i * kTile], &buf[i * kTile] + w, dst);
        }
      }
    }
  });
}

}  // namespace

Array3<float> squared_distance_to(const Array3<std::uint8_t>& feature, const std::array<double, 3>& s) {
  const size_t nz = feature.nz(), ny = feature.ny(), nx = feature.nx();
  Array3<float> d(nz, ny, nx);
  // Along x, straight from the mask.
  tbb::parallel_for(tbb::blocked_range<size_t>(0, nz * ny, 16), [&](const auto& r) {
    Envelope e;
    e.reserve(nx);
    for (size_t row = r.begin(); row < r.end(); ++row) {
      const std::uint8_t* m = feature.data() + row * nx;
      float* out = d.data() + row * nx;
      for (size_t x = 0; x < nx; ++x) out[x] = m[x] ? 0.0f : kInf;
      transform_line(out, static_cast<int>(nx), s[2] * s[2], e);
    }
  });
  if (ny > 1) transform_strided(d, 1, s[1] * s[1]);
  if (nz > 1) transform_strided(d, 0, s[0] * s[0]);
  return d;
}

Array3<float> distance_to(const Array3<std::uint8_t>& feature, const std::array<double, 3>& s) {
  Array3<float> d = squared_distance_to(feature, s);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, d.size(), 1 << 16), [&](const auto& r) {
    for (size_t i = r.begin(); i < r.end(); ++i) d.data()[i] = std::sqrt(d.data()[i]);
  });
  return d;
}

Array3<float> distance_map(const Array3<std::uint8_t>& mask, const std::array<double, 3>& s) {
  Array3<std::uint8_t> pore(mask.nz(), mask.ny(), mask.nx());
  for (size_t i = 0; i < mask.size(); ++i) pore.data()[i] = mask.data()[i] ? 0 : 1;
  return distance_to(pore, s);
}

Array3<float> signed_distance(const Array3<std::uint8_t>& inside, const std::array<double, 3>& s) {
  Array3<float> out = distance_to(inside, s);  // 0 inside, distance outside
  Array3<float> in = distance_map(inside, s);  // distance inside, 0 outside
  const float half = static_cast<float>(0.5 * std::min({s[0], s[1], s[2]}));
  tbb::parallel_for(tbb::blocked_range<size_t>(0, out.size(), 1 << 16), [&](const auto& r) {
    for (size_t i = r.begin(); i < r.end(); ++i)
      out.data()[i] = inside.data()[i] ? -(in.data()[i] - half) : out.data()[i] - half;
  });
  return out;
}

}  // namespace idem::image
