// The tridiagonal and cyclic tridiagonal line solvers of line_solver.hpp.
#include "line_solver.hpp"

namespace idem::cfd::detail {

LineFactors factor_line(const std::vector<std::array<double, 3>>& rows, bool cyclic, double beta) {
  LineFactors f;
  const int n = static_cast<int>(rows.size());
  f.n = n;
  f.cyclic = cyclic;
  std::vector<double> lo(n), di(n), up(n);
  for (int i = 0; i < n; ++i) {
    lo[i] = -beta * rows[i][0];
    di[i] = 1.0 - beta * rows[i][1];
    up[i] = -beta * rows[i][2];
  }
  if (cyclic && n == 2) {
    f.d2 = di[0];
    f.o2 = lo[0] + up[0];
    return f;
  }
  double alpha = 0;  // bottom-left corner
  if (cyclic) {      // the corners couple the line's two ends: row 0's "lower", row n−1's "upper"
    f.top_right = lo[0];
    alpha = up[n - 1];
    f.gamma = -di[0];
    di[0] -= f.gamma;
    di[n - 1] -= alpha * f.top_right / f.gamma;
  }
  f.lower = lo;
  f.cp.assign(n, 0.0);
  f.inv.assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    const double pivot = di[i] - (i > 0 ? lo[i] * f.cp[i - 1] : 0.0);
    f.inv[i] = 1.0 / pivot;
    f.cp[i] = i < n - 1 ? up[i] * f.inv[i] : 0.0;
  }
  if (cyclic) {
    f.z.assign(n, 0.0);
    f.z[0] = f.gamma;
    f.z[n - 1] = alpha;
    for (int i = 0; i < n; ++i) f.z[i] = (f.z[i] - (i > 0 ? lo[i] * f.z[i - 1] : 0.0)) * f.inv[i];
    for (int i = n - 2; i >= 0; --i) f.z[i] -= f.cp[i] * f.z[i + 1];
    f.denominator = 1.0 + f.z[0] + f.top_right * f.z[n - 1] / f.gamma;
  }
  return f;
}

void solve_line(const LineFactors& f, double* x, std::ptrdiff_t stride) {
  const int n = f.n;
  if (f.cyclic && n == 2) {
    const double r0 = x[0], r1 = x[stride], det = f.d2 * f.d2 - f.o2 * f.o2;
    x[0] = (f.d2 * r0 - f.o2 * r1) / det;
    x[stride] = (f.d2 * r1 - f.o2 * r0) / det;
    return;
  }
  x[0] *= f.inv[0];
  for (int i = 1; i < n; ++i) x[i * stride] = (x[i * stride] - f.lower[i] * x[(i - 1) * stride]) * f.inv[i];
  for (int i = n - 2; i >= 0; --i) x[i * stride] -= f.cp[i] * x[(i + 1) * stride];
  if (f.cyclic) {
    const double fact = (x[0] + f.top_right * x[(n - 1) * stride] / f.gamma) / f.denominator;
    for (int i = 0; i < n; ++i) x[i * stride] -= fact * f.z[i];
  }
}

void solve_line_block(const LineFactors& f, double* data, const std::ptrdiff_t* offsets, int count) {
  const int n = f.n;
  if (f.cyclic && n == 2) {
    for (int q = 0; q < count; ++q) solve_line(f, data + offsets[q], 1);
    return;
  }
  double* x[kLineBlock];
  for (int q = 0; q < count; ++q) {
    x[q] = data + offsets[q];
    x[q][0] *= f.inv[0];
  }
  for (int i = 1; i < n; ++i) {
    const double l = f.lower[i], iv = f.inv[i];
    for (int q = 0; q < count; ++q) x[q][i] = (x[q][i] - l * x[q][i - 1]) * iv;
  }
  for (int i = n - 2; i >= 0; --i) {
    const double c = f.cp[i];
    for (int q = 0; q < count; ++q) x[q][i] -= c * x[q][i + 1];
  }
  if (f.cyclic)
    for (int q = 0; q < count; ++q) {
      const double fact = (x[q][0] + f.top_right * x[q][n - 1] / f.gamma) / f.denominator;
      for (int i = 0; i < n; ++i) x[q][i] -= fact * f.z[i];
    }
}

void solve_lines(const LineFactors& f, double* x0, std::ptrdiff_t stride, int width, const double* add) {
  const int n = f.n;
  if (f.cyclic && n == 2) {
    for (int q = 0; q < width; ++q) {
      solve_line(f, x0 + q, stride);
      if (add) {
        x0[q] += add[q];
        x0[q + stride] += add[q + stride];
      }
    }
    return;
  }
  for (int q = 0; q < width; ++q) x0[q] *= f.inv[0];
  for (int i = 1; i < n; ++i) {
    double* row = x0 + i * stride;
    const double* prev = row - stride;
    const double l = f.lower[i], iv = f.inv[i];
    for (int q = 0; q < width; ++q) row[q] = (row[q] - l * prev[q]) * iv;
  }
  // Not cyclic: row i + 1 is final once row i has used it.
  const bool add_now = add && !f.cyclic;
  for (int i = n - 2; i >= 0; --i) {
    double* row = x0 + i * stride;
    double* next = row + stride;
    const double c = f.cp[i];
    if (add_now) {
      const double* a = add + (i + 1) * stride;
#pragma GCC ivdep
      for (int q = 0; q < width; ++q) {
        row[q] -= c * next[q];
        next[q] += a[q];
      }
    } else {
      for (int q = 0; q < width; ++q) row[q] -= c * next[q];
    }
  }
  if (add_now)
    for (int q = 0; q < width; ++q) x0[q] += add[q];
  if (f.cyclic) {
    const double* last = x0 + (n - 1) * stride;
    for (int q = 0; q < width; ++q) {
      const double fact = (x0[q] + f.top_right * last[q] / f.gamma) / f.denominator;
      for (int i = 0; i < n; ++i) x0[q + i * stride] -= fact * f.z[i];
    }
    if (add)
      for (int i = 0; i < n; ++i) {
        double* row = x0 + i * stride;
        const double* a = add + i * stride;
        for (int q = 0; q < width; ++q) row[q] += a[q];
      }
  }
}

}  // namespace idem::cfd::detail
