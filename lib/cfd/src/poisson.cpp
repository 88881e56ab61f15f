// Pressure Poisson solvers: exact FFTW real-to-real transforms, and Jacobi-preconditioned CG.
#include "idem/cfd/poisson.hpp"

#include <fftw3.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <cmath>
#include <memory>
#include <mutex>

#include "idem/cfd/options.hpp"
#include "idem/core/error.hpp"
#include "idem/core/parallel.hpp"
#include "idem/core/strings.hpp"
#include "fft_planes.hpp"

namespace idem::cfd {

namespace {
constexpr double kPi = 3.14159265358979323846;

// FFTW's parallel loops run as TBB tasks, so they obey idem's --threads like every other loop.
void tbb_parallel_loop(void* (*work)(char*), char* jobdata, size_t elsize, int njobs, void*) {
  tbb::parallel_for(0, njobs, [&](int i) { work(jobdata + elsize * static_cast<size_t>(i)); });
}
}  // namespace

namespace detail {

std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}

void init_fftw_threads() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (fftw_init_threads() == 0) throw Error(ExitCode::kNumerical, "cannot initialise FFTW threads");
    fftw_make_planner_thread_safe();
    fftw_threads_set_callback(tbb_parallel_loop, nullptr);
  });
}

bool thomas_factors(const Grid& grid, const std::array<PoissonAxis, 3>& axes, int i, int j, double* inv, double* cp,
                    std::size_t stride) {
  const int nx = grid.cells[0], ny = grid.cells[1], nz = grid.cells[2];
  const double hz = grid.spacing(2), a = 1.0 / (hz * hz);
  const bool dlo = is_dirichlet_lo(axes[2]), dhi = is_dirichlet_hi(axes[2]);
  const double lxy =
      poisson_eigenvalue(axes[0], i, nx, grid.spacing(0)) + poisson_eigenvalue(axes[1], j, ny, grid.spacing(1));
  const bool pinned = lxy == 0.0 && !dlo && !dhi;
  double cprev = 0;
  for (int k = 0; k < nz; ++k) {
    double diag = lxy - 2.0 * a;
    if (k == 0) diag += dlo ? -a : a;
    if (k == nz - 1) diag += dhi ? -a : a;
    const std::size_t q = static_cast<std::size_t>(k) * stride;
    if (pinned && k == 0) {
      inv[q] = 1.0;
      cp[q] = 0.0;
      cprev = 0.0;
      continue;
    }
    const double denom = diag - (k > 0 ? a * cprev : 0.0);
    inv[q] = 1.0 / denom;
    cp[q] = (k < nz - 1) ? a * inv[q] : 0.0;
    cprev = cp[q];
  }
  return pinned;
}

PlaneTransforms::PlaneTransforms(int nx, int ny, int planes, const std::array<PoissonAxis, 3>& axes, unsigned flags,
                                 double* buf)
    : nx_(nx), n_(static_cast<std::size_t>(nx) * ny * planes), buf_(buf) {
  const int nz_ = planes;
  const std::size_t modes_ = static_cast<std::size_t>(nx) * ny;
  // Along x with walls at both ends (the common case) the DCT-II/III pair is computed through a
  // real FFT of the even-odd reordered line (Makhoul 1980): the same values as FFTW's REDFT10/01
  // and the same scale, without the scratch buffer FFTW's r2r plans allocate on every call.
  dct_x_ = nx > 1 && axes[0] == PoissonAxis::kNeumannNeumann;
  std::vector<int> dims;
  std::vector<fftw_r2r_kind> fwd, bwd;
  std::vector<fftw_iodim> loops;  // the lines each FFTW transform runs over
  double norm = 1.0;
  auto kinds = [&](PoissonAxis axis, int n) {
    switch (axis) {
      case PoissonAxis::kPeriodic: fwd.push_back(FFTW_R2HC); bwd.push_back(FFTW_HC2R); norm *= n; break;
      case PoissonAxis::kNeumannNeumann: fwd.push_back(FFTW_REDFT10); bwd.push_back(FFTW_REDFT01); norm *= 2.0 * n; break;
      case PoissonAxis::kDirichletDirichlet: fwd.push_back(FFTW_RODFT10); bwd.push_back(FFTW_RODFT01); norm *= 2.0 * n; break;
      case PoissonAxis::kNeumannDirichlet: fwd.push_back(FFTW_REDFT11); bwd.push_back(FFTW_REDFT11); norm *= 2.0 * n; break;
      case PoissonAxis::kDirichletNeumann: fwd.push_back(FFTW_RODFT11); bwd.push_back(FFTW_RODFT11); norm *= 2.0 * n; break;
    }
  };
  // FFTW transforms: y, and x unless it goes through the reordered FFT.
  std::vector<fftw_iodim> tdims;
  if (ny > 1) {
    tdims.push_back({ny, nx, nx});
    kinds(axes[1], ny);
  }
  if (nx > 1 && !dct_x_) {
    tdims.push_back({nx, 1, 1});
    kinds(axes[0], nx);
  }
  if (dct_x_) {
    loops.push_back({nx, 1, 1});  // y lines at every x
    norm *= 2.0 * nx;
  }
  loops.push_back({nz_, static_cast<int>(modes_), static_cast<int>(modes_)});
  rank_ = static_cast<int>(tdims.size());
  scale_ = 1.0 / norm;
  std::lock_guard<std::mutex> lock(planner_mutex());
  init_fftw_threads();
  fftw_plan_with_nthreads(thread_count());
  if (rank_ > 0) {
    fwd_ = fftw_plan_guru_r2r(rank_, tdims.data(), static_cast<int>(loops.size()), loops.data(), buf_, buf_,
                              fwd.data(), flags);
    bwd_ = fftw_plan_guru_r2r(rank_, tdims.data(), static_cast<int>(loops.size()), loops.data(), buf_, buf_,
                              bwd.data(), flags);
    if (!fwd_ || !bwd_) throw Error(ExitCode::kNumerical, "FFTW could not plan the pressure transforms");
  }
  if (dct_x_) {
    work_ = static_cast<double*>(fftw_malloc(sizeof(double) * n_));
    if (!work_) throw std::bad_alloc();
    const fftw_r2r_kind r2hc = FFTW_R2HC, hc2r = FFTW_HC2R;
    const int lines = static_cast<int>(n_ / nx);
    r2hc_ = fftw_plan_many_r2r(1, &nx_, lines, work_, nullptr, 1, nx, work_, nullptr, 1, nx, &r2hc, flags);
    hc2r_ = fftw_plan_many_r2r(1, &nx_, lines, work_, nullptr, 1, nx, work_, nullptr, 1, nx, &hc2r, flags);
    if (!r2hc_ || !hc2r_) throw Error(ExitCode::kNumerical, "FFTW could not plan the pressure transforms");
    cos_.resize(nx);
    sin_.resize(nx);
    for (int k = 0; k < nx; ++k) {
      cos_[k] = std::cos(kPi * k / (2.0 * nx));
      sin_[k] = std::sin(kPi * k / (2.0 * nx));
    }
  }
}

PlaneTransforms::~PlaneTransforms() {
  std::lock_guard<std::mutex> lock(planner_mutex());
  for (fftw_plan p : {fwd_, bwd_, r2hc_, hc2r_})
    if (p) fftw_destroy_plan(p);
  if (work_) fftw_free(work_);
}

void PlaneTransforms::forward() {
  if (dct_x_) dct2_x();
  if (rank_ > 0) fftw_execute(fwd_);
}

void PlaneTransforms::backward() {
  if (rank_ > 0) fftw_execute(bwd_);
  if (dct_x_) dct3_x();
}

  // FFTW's REDFT10 along every x line of buf_: Y_k = 2 Re(e^{−iπk/2n} V_k), V the DFT of the
  // line reordered as x_0, x_2, x_4, …, x_5, x_3, x_1.
void PlaneTransforms::dct2_x() {
    const int n = nx_;
    const std::size_t lines = n_ / n;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, lines, 64), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t l = r.begin(); l != r.end(); ++l) {
        const double* x = buf_ + l * n;
        double* v = work_ + l * n;
        for (int j = 0; 2 * j < n; ++j) v[j] = x[2 * j];
        for (int j = 0; 2 * j + 1 < n; ++j) v[n - 1 - j] = x[2 * j + 1];
      }
    });
    fftw_execute(r2hc_);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, lines, 64), [&](const tbb::blocked_range<std::size_t>& r) {
      const double* c = cos_.data();
      const double* sn = sin_.data();
      const int half = (n + 1) / 2;  // k < half: 2k < n
      for (std::size_t l = r.begin(); l != r.end(); ++l) {
        const double* hc = work_ + l * n;  // halfcomplex: Re V_k at k, Im V_k at n − k
        double* y = buf_ + l * n;
        y[0] = 2.0 * hc[0];
#pragma GCC ivdep
        for (int k = 1; k < half; ++k) y[k] = 2.0 * (c[k] * hc[k] + sn[k] * hc[n - k]);
        if (n % 2 == 0) y[n / 2] = 2.0 * (c[n / 2] * hc[n / 2] + sn[n / 2] * 0.0);
#pragma GCC ivdep
        for (int k = n / 2 + 1; k < n; ++k) y[k] = 2.0 * (c[k] * hc[n - k] + sn[k] * -hc[k]);  // V_k = conj(V_{n−k})
      }
    });
  }
  // FFTW's REDFT01 (2n times the inverse of dct2_x): V_k = e^{iπk/2n} (Y_k − i Y_{n−k})/2,
  // inverse real FFT, and the line put back in order.
void PlaneTransforms::dct3_x() {
    const int n = nx_;
    const std::size_t lines = n_ / n;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, lines, 64), [&](const tbb::blocked_range<std::size_t>& r) {
      const double* c = cos_.data();
      const double* sn = sin_.data();
      const int half = (n + 1) / 2;  // k < half: 2k < n
      for (std::size_t l = r.begin(); l != r.end(); ++l) {
        const double* y = buf_ + l * n;
        double* hc = work_ + l * n;
        hc[0] = 0.5 * y[0];
#pragma GCC ivdep
        for (int k = 1; k < half; ++k) {
          const double zr = 0.5 * y[k], zi = -0.5 * y[n - k];
          hc[k] = c[k] * zr - sn[k] * zi;
          hc[n - k] = sn[k] * zr + c[k] * zi;
        }
        if (n % 2 == 0) {
          const int k = n / 2;
          const double zr = 0.5 * y[k], zi = -0.5 * y[n - k];
          hc[k] = c[k] * zr - sn[k] * zi;
        }
      }
    });
    fftw_execute(hc2r_);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, lines, 64), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t l = r.begin(); l != r.end(); ++l) {
        const double* v = work_ + l * n;
        double* x = buf_ + l * n;
        for (int j = 0; 2 * j < n; ++j) x[2 * j] = 2.0 * v[j];
        for (int j = 0; 2 * j + 1 < n; ++j) x[2 * j + 1] = 2.0 * v[n - 1 - j];
      }
    });
  }


}  // namespace detail

namespace {
using detail::init_fftw_threads;
using detail::is_dirichlet_hi;
using detail::is_dirichlet_lo;
using detail::planner_mutex;

// Row-major [z][y][x] index helpers.
struct Dims {
  int nx, ny, nz;
  std::size_t n() const { return static_cast<std::size_t>(nx) * ny * nz; }
};

class FftPoisson final : public PoissonSolver {
 public:
  FftPoisson(const Grid& grid, const std::array<PoissonAxis, 3>& axes, const std::string& planner)
      : grid_(grid), axes_(axes) {
    const Dims d{grid.cells[0], grid.cells[1], grid.cells[2]};
    n_ = d.n();
    buf_ = static_cast<double*>(fftw_malloc(sizeof(double) * n_));
    if (!buf_) throw std::bad_alloc();
    std::fill(buf_, buf_ + n_, 0.0);

    // Transforms along the axes longer than one cell, slowest (z) first as FFTW wants.
    std::vector<int> dims;
    std::vector<fftw_r2r_kind> fwd, bwd;
    double norm = 1.0;
    for (int axis = 2; axis >= 0; --axis) {
      const int n = grid.cells[axis];
      if (n == 1) continue;
      dims.push_back(n);
      switch (axes[axis]) {
        case PoissonAxis::kPeriodic: fwd.push_back(FFTW_R2HC); bwd.push_back(FFTW_HC2R); norm *= n; break;
        case PoissonAxis::kNeumannNeumann: fwd.push_back(FFTW_REDFT10); bwd.push_back(FFTW_REDFT01); norm *= 2.0 * n; break;
        case PoissonAxis::kDirichletDirichlet: fwd.push_back(FFTW_RODFT10); bwd.push_back(FFTW_RODFT01); norm *= 2.0 * n; break;
        case PoissonAxis::kNeumannDirichlet: fwd.push_back(FFTW_REDFT11); bwd.push_back(FFTW_REDFT11); norm *= 2.0 * n; break;
        case PoissonAxis::kDirichletNeumann: fwd.push_back(FFTW_RODFT11); bwd.push_back(FFTW_RODFT11); norm *= 2.0 * n; break;
      }
    }
    rank_ = static_cast<int>(dims.size());
    if (rank_ > 0) {
      const unsigned flags = (planner == "measure" ? FFTW_MEASURE : FFTW_ESTIMATE);
      std::lock_guard<std::mutex> lock(planner_mutex());
      init_fftw_threads();
      fftw_plan_with_nthreads(thread_count());
      fwd_ = fftw_plan_r2r(rank_, dims.data(), buf_, buf_, fwd.data(), flags);
      bwd_ = fftw_plan_r2r(rank_, dims.data(), buf_, buf_, bwd.data(), flags);
      if (!fwd_ || !bwd_) throw Error(ExitCode::kNumerical, "FFTW could not plan the pressure transforms");
      std::fill(buf_, buf_ + n_, 0.0);  // FFTW_MEASURE overwrites the buffer
    }

    // 1/(λ_x + λ_y + λ_z), with the transforms' scale folded in; 0 for the null mode.
    std::array<std::vector<double>, 3> lam;
    for (int a = 0; a < 3; ++a) {
      lam[a].resize(grid.cells[a]);
      for (int k = 0; k < grid.cells[a]; ++k)
        lam[a][k] = poisson_eigenvalue(axes[a], k, grid.cells[a], grid.spacing(a));
    }
    singular_ = true;
    for (int a = 0; a < 3; ++a)
      if (lam[a][0] != 0.0) singular_ = false;
    scale_.resize(n_);
    for (int k = 0; k < d.nz; ++k)
      for (int j = 0; j < d.ny; ++j)
        for (int i = 0; i < d.nx; ++i) {
          const double l = lam[0][i] + lam[1][j] + lam[2][k];
          scale_[(static_cast<std::size_t>(k) * d.ny + j) * d.nx + i] = (l == 0.0) ? 0.0 : 1.0 / (l * norm);
        }
  }

  ~FftPoisson() override {
    std::lock_guard<std::mutex> lock(planner_mutex());
    if (fwd_) fftw_destroy_plan(fwd_);
    if (bwd_) fftw_destroy_plan(bwd_);
    fftw_free(buf_);
  }

  double* rhs() override { return buf_; }
  bool singular() const override { return singular_; }

  void solve() override {
    if (rank_ > 0) fftw_execute(fwd_);
    double* b = buf_;
    const double* s = scale_.data();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n_, 16384),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t m = r.begin(); m != r.end(); ++m) b[m] *= s[m];
                      });
    if (rank_ > 0) fftw_execute(bwd_);
  }

 private:
  Grid grid_;
  std::array<PoissonAxis, 3> axes_;
  std::size_t n_ = 0;
  double* buf_ = nullptr;
  fftw_plan fwd_ = nullptr, bwd_ = nullptr;
  int rank_ = 0;
  std::vector<double> scale_;
  bool singular_ = false;
};

// Transforms along x and y only, and for every (x, y) mode the tridiagonal system along z
// solved directly (Thomas algorithm, factors computed once): the same exact solve as a third
// transform, with one transform pass fewer and O(n) work along z (Schumann & Sweet 1988, the
// "FFT + tridiagonal" fast Poisson solver). Used when z is not periodic.
class FftTridiagonalPoisson final : public PoissonSolver {
 public:
  FftTridiagonalPoisson(const Grid& grid, const std::array<PoissonAxis, 3>& axes, const std::string& planner)
      : nz_(grid.cells[2]) {
    const int nx = grid.cells[0], ny = grid.cells[1];
    modes_ = static_cast<std::size_t>(nx) * ny;
    n_ = modes_ * nz_;
    buf_ = static_cast<double*>(fftw_malloc(sizeof(double) * n_));
    if (!buf_) throw std::bad_alloc();
    std::fill(buf_, buf_ + n_, 0.0);
    const unsigned flags = (planner == "measure" ? FFTW_MEASURE : FFTW_ESTIMATE);
    transforms_ = std::make_unique<detail::PlaneTransforms>(nx, ny, nz_, axes, flags, buf_);
    scale_ = transforms_->scale();
    std::fill(buf_, buf_ + n_, 0.0);
    // The tridiagonal system of each mode: off-diagonals a = 1/h_z², diagonal λ_xy − 2a with the
    // end closures (Neumann +a, Dirichlet −a). Thomas factors, stored [z][mode].
    const double hz = grid.spacing(2);
    a_ = 1.0 / (hz * hz);
    cp_.assign(n_, 0.0);
    inv_.assign(n_, 0.0);
    singular_ = false;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t m = static_cast<std::size_t>(j) * nx + i;
        // The null mode (every closure Neumann or periodic): φ_0 = 0 replaces the first row.
        if (detail::thomas_factors(grid, axes, i, j, inv_.data() + m, cp_.data() + m, modes_)) {
          singular_ = true;
          pinned_mode_ = m;
        }
      }
  }

  ~FftTridiagonalPoisson() override {
    transforms_.reset();
    fftw_free(buf_);
  }

  double* rhs() override { return buf_; }
  bool singular() const override { return singular_; }

  void solve() override {
    transforms_->forward();
    double* d = buf_;
    const std::size_t modes = modes_;
    const int nz = nz_;
    if (singular_) {
      // Compatibility: the null mode's right-hand side sums to zero (round-off removed exactly),
      // and its first value is pinned.
      double sum = 0;
      for (int k = 0; k < nz; ++k) sum += d[static_cast<std::size_t>(k) * modes + pinned_mode_];
      for (int k = 0; k < nz; ++k) d[static_cast<std::size_t>(k) * modes + pinned_mode_] -= sum / nz;
      d[pinned_mode_] = 0.0;
    }
    const double a = a_, s = scale_;
    const double* cp = cp_.data();
    const double* inv = inv_.data();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, modes, 512), [&](const tbb::blocked_range<std::size_t>& r) {
      const std::size_t m0 = r.begin(), m1 = r.end();
      for (std::size_t m = m0; m < m1; ++m) d[m] = s * d[m] * inv[m];
      for (int k = 1; k < nz; ++k) {
        double* row = d + static_cast<std::size_t>(k) * modes;
        const double* prev = row - modes;
        const double* iv = inv + static_cast<std::size_t>(k) * modes;
        for (std::size_t m = m0; m < m1; ++m) row[m] = (s * row[m] - a * prev[m]) * iv[m];
      }
      for (int k = nz - 2; k >= 0; --k) {
        double* row = d + static_cast<std::size_t>(k) * modes;
        const double* next = row + modes;
        const double* c = cp + static_cast<std::size_t>(k) * modes;
        for (std::size_t m = m0; m < m1; ++m) row[m] -= c[m] * next[m];
      }
    });
    if (singular_) {
      double sum = 0;
      for (int k = 0; k < nz; ++k) sum += d[static_cast<std::size_t>(k) * modes + pinned_mode_];
      for (int k = 0; k < nz; ++k) d[static_cast<std::size_t>(k) * modes + pinned_mode_] -= sum / nz;
    }
    transforms_->backward();
  }

 private:
  int nz_;
  std::unique_ptr<detail::PlaneTransforms> transforms_;
  std::size_t modes_ = 0, n_ = 0, pinned_mode_ = 0;
  double* buf_ = nullptr;
  double scale_ = 1.0, a_ = 0.0;
  std::vector<double> cp_, inv_;
  bool singular_ = false;
};

// Deterministic parallel sums: fixed blocks, added in block order.
template <class F>
double ordered_sum(std::size_t n, F term) {
  constexpr std::size_t kBlock = 8192;
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<double> part(blocks, 0.0);
  tbb::parallel_for(std::size_t(0), blocks, [&](std::size_t b) {
    double s = 0;
    const std::size_t end = std::min(n, (b + 1) * kBlock);
    for (std::size_t m = b * kBlock; m < end; ++m) s += term(m);
    part[b] = s;
  });
  double s = 0;
  for (double p : part) s += p;
  return s;
}

class CgPoisson final : public PoissonSolver {
 public:
  CgPoisson(const Grid& grid, const std::array<PoissonAxis, 3>& axes, double tolerance)
      : grid_(grid), axes_(axes), tol_(tolerance) {
    n_ = grid.cell_count();
    b_.assign(n_, 0.0);
    singular_ = true;
    for (int a = 0; a < 3; ++a)
      if (poisson_eigenvalue(axes[a], 0, grid.cells[a], grid.spacing(a)) != 0.0) singular_ = false;
    // Diagonal of −L, for the Jacobi preconditioner.
    std::vector<double> one(n_, 0.0);
    diag_.assign(n_, 0.0);
    const int nx = grid.cells[0], ny = grid.cells[1], nz = grid.cells[2];
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const int idx[3] = {i, j, k};
          double d = 0;
          for (int a = 0; a < 3; ++a) {
            const double h2 = grid.spacing(a) * grid.spacing(a);
            const int n = grid.cells[a];
            auto side = [&](bool at_edge, bool dirichlet) {
              if (!at_edge || axes[a] == PoissonAxis::kPeriodic) return 1.0;
              return dirichlet ? 2.0 : 0.0;
            };
            if (axes[a] == PoissonAxis::kPeriodic) {
              d += (n == 1 ? 0.0 : 2.0) / h2;
            } else {
              d += (side(idx[a] == 0, is_dirichlet_lo(axes[a])) + side(idx[a] == n - 1, is_dirichlet_hi(axes[a]))) / h2;
            }
          }
          diag_[(static_cast<std::size_t>(k) * ny + j) * nx + i] = d > 0 ? d : 1.0;
        }
  }

  double* rhs() override { return b_.data(); }
  bool singular() const override { return singular_; }
  int iterations() const override { return iterations_; }

  // Solves (−L) φ = −b, symmetric positive (semi)definite, from φ = 0.
  void solve() override {
    const std::size_t n = n_;
    std::vector<double> x(n, 0.0), r(n), z(n), p(n), q(n);
    if (singular_) remove_mean(b_);
    for (std::size_t m = 0; m < n; ++m) r[m] = -b_[m];
    const double bnorm = std::sqrt(ordered_sum(n, [&](std::size_t m) { return r[m] * r[m]; }));
    iterations_ = 0;
    if (bnorm == 0.0) {
      std::fill(b_.begin(), b_.end(), 0.0);
      return;
    }
    auto precondition = [&] {
      tbb::parallel_for(std::size_t(0), n, [&](std::size_t m) { z[m] = r[m] / diag_[m]; });
    };
    precondition();
    p = z;
    double rz = ordered_sum(n, [&](std::size_t m) { return r[m] * z[m]; });
    const int max_iter = static_cast<int>(std::min<std::size_t>(100000, 20 * n + 100));
    for (int it = 1; it <= max_iter; ++it) {
      apply_laplacian(grid_, axes_, p.data(), q.data());
      for (std::size_t m = 0; m < n; ++m) q[m] = -q[m];
      const double pq = ordered_sum(n, [&](std::size_t m) { return p[m] * q[m]; });
      if (!(pq > 0)) break;
      const double alpha = rz / pq;
      tbb::parallel_for(std::size_t(0), n, [&](std::size_t m) {
        x[m] += alpha * p[m];
        r[m] -= alpha * q[m];
      });
      if (singular_) remove_mean(r);
      const double rnorm = std::sqrt(ordered_sum(n, [&](std::size_t m) { return r[m] * r[m]; }));
      iterations_ = it;
      if (!std::isfinite(rnorm))
        throw NumericalError(cat("pressure CG diverged at iteration ", it, " (residual not finite)"));
      if (rnorm <= tol_ * bnorm) break;
      precondition();
      const double rz_new = ordered_sum(n, [&](std::size_t m) { return r[m] * z[m]; });
      const double beta = rz_new / rz;
      rz = rz_new;
      tbb::parallel_for(std::size_t(0), n, [&](std::size_t m) { p[m] = z[m] + beta * p[m]; });
      if (it == max_iter)
        throw NumericalError(cat("pressure CG did not reach the relative residual ", tol_, " in ", max_iter,
                                 " iterations (residual ", rnorm / bnorm, "); use pressure_solver: fft"));
    }
    if (singular_) remove_mean(x);
    std::copy(x.begin(), x.end(), b_.begin());  // in place: rhs() stays valid
  }

 private:
  void remove_mean(std::vector<double>& v) const {
    const double mean = ordered_sum(v.size(), [&](std::size_t m) { return v[m]; }) / static_cast<double>(v.size());
    for (double& x : v) x -= mean;
  }

  Grid grid_;
  std::array<PoissonAxis, 3> axes_;
  double tol_;
  std::size_t n_ = 0;
  std::vector<double> b_, diag_;
  bool singular_ = false;
  int iterations_ = 0;
};

}  // namespace

std::array<PoissonAxis, 3> poisson_axes(const Boundaries& b) {
  std::array<PoissonAxis, 3> out{};
  for (int a = 0; a < 3; ++a) {
    const BoundaryType lo = b[face_index(a, 0)].type, hi = b[face_index(a, 1)].type;
    if (lo == BoundaryType::kPeriodic || hi == BoundaryType::kPeriodic) {
      out[a] = PoissonAxis::kPeriodic;
      continue;
    }
    const bool dlo = lo == BoundaryType::kOutlet, dhi = hi == BoundaryType::kOutlet;
    out[a] = dlo ? (dhi ? PoissonAxis::kDirichletDirichlet : PoissonAxis::kDirichletNeumann)
                 : (dhi ? PoissonAxis::kNeumannDirichlet : PoissonAxis::kNeumannNeumann);
  }
  return out;
}

double poisson_eigenvalue(PoissonAxis axis, int k, int n, double h) {
  double theta = 0;
  switch (axis) {
    case PoissonAxis::kPeriodic: theta = 2.0 * kPi * k / n; break;
    case PoissonAxis::kNeumannNeumann: theta = kPi * k / n; break;
    case PoissonAxis::kDirichletDirichlet: theta = kPi * (k + 1.0) / n; break;
    case PoissonAxis::kNeumannDirichlet:
    case PoissonAxis::kDirichletNeumann: theta = kPi * (k + 0.5) / n; break;
  }
  if (k == 0 && (axis == PoissonAxis::kPeriodic || axis == PoissonAxis::kNeumannNeumann)) return 0.0;
  return -(2.0 - 2.0 * std::cos(theta)) / (h * h);
}

void apply_laplacian(const Grid& grid, const std::array<PoissonAxis, 3>& axes, const double* phi, double* out) {
  const int nx = grid.cells[0], ny = grid.cells[1], nz = grid.cells[2];
  const std::array<std::ptrdiff_t, 3> stride = {1, nx, static_cast<std::ptrdiff_t>(nx) * ny};
  std::array<double, 3> ih2;
  for (int a = 0; a < 3; ++a) ih2[a] = 1.0 / (grid.spacing(a) * grid.spacing(a));
  tbb::parallel_for(0, nz, [&](int k) {
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const int idx[3] = {i, j, k};
        const std::ptrdiff_t m = (static_cast<std::ptrdiff_t>(k) * ny + j) * nx + i;
        double sum = 0;
        for (int a = 0; a < 3; ++a) {
          const int n = grid.cells[a];
          const double c = phi[m];
          double lo, hi;
          if (axes[a] == PoissonAxis::kPeriodic) {
            lo = phi[idx[a] == 0 ? m + (n - 1) * stride[a] : m - stride[a]];
            hi = phi[idx[a] == n - 1 ? m - (n - 1) * stride[a] : m + stride[a]];
          } else {
            lo = idx[a] == 0 ? (is_dirichlet_lo(axes[a]) ? -c : c) : phi[m - stride[a]];
            hi = idx[a] == n - 1 ? (is_dirichlet_hi(axes[a]) ? -c : c) : phi[m + stride[a]];
          }
          sum += (lo - 2.0 * c + hi) * ih2[a];
        }
        out[m] = sum;
      }
  });
}

std::unique_ptr<PoissonSolver> PoissonSolver::create(const std::string& kind, const Grid& grid,
                                                     const std::array<PoissonAxis, 3>& axes,
                                                     const std::string& planner, double cg_tolerance) {
  if (kind == "fft") {
    if (axes[2] == PoissonAxis::kPeriodic) return std::make_unique<FftPoisson>(grid, axes, planner);
    return std::make_unique<FftTridiagonalPoisson>(grid, axes, planner);
  }
  if (kind == "fft3") return std::make_unique<FftPoisson>(grid, axes, planner);
  if (kind == "cg") return std::make_unique<CgPoisson>(grid, axes, cg_tolerance);
  throw ConfigError(cat("pressure solver: ", pressure_solvers().problem(kind)));
}

}  // namespace idem::cfd
