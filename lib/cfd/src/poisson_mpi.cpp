// The z-slab distributed FFT + tridiagonal Poisson solver (poisson_mpi.hpp).
#include "idem/cfd/poisson_mpi.hpp"

#include <fftw3-mpi.h>
#include <mpi.h>

#include <algorithm>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "fft_planes.hpp"
#include "idem/core/error.hpp"
#include "idem/core/parallel.hpp"
#include "idem/core/strings.hpp"

namespace idem::cfd {

struct MpiFftPoisson::Impl {
  int nx = 0, ny = 0, nz = 0;
  std::ptrdiff_t local_nz = 0, z0 = 0, local_modes = 0, mode0 = 0;
  std::size_t modes = 0;
  double* buf = nullptr;  // the planes [z - z0][y][x], then (transposed) the lines [mode - mode0][z]
  std::unique_ptr<detail::PlaneTransforms> transforms;
  fftw_plan to_modes = nullptr, to_planes = nullptr;
  double scale = 1.0, a = 0.0;
  std::vector<double> cp, inv;  // Thomas factors [mode - mode0][z]
  bool singular = false;
  std::ptrdiff_t pinned = -1;  // the null mode's local index, when this rank holds it

  ~Impl() {
    transforms.reset();
    std::lock_guard<std::mutex> lock(detail::planner_mutex());
    for (fftw_plan p : {to_modes, to_planes})
      if (p) fftw_destroy_plan(p);
    if (buf) fftw_free(buf);
  }
};

MpiFftPoisson::MpiFftPoisson(const Grid& grid, const std::array<PoissonAxis, 3>& axes, const std::string& planner)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) throw std::logic_error("cfd::MpiFftPoisson: MPI is not initialised");
  if (axes[2] == PoissonAxis::kPeriodic)
    throw ConfigError("the distributed Poisson solver splits z into slabs and solves along z directly: a periodic z "
                      "is not supported (use walls or an outlet along z, or one rank)");
  s.nx = grid.cells[0], s.ny = grid.cells[1], s.nz = grid.cells[2];
  s.modes = static_cast<std::size_t>(s.nx) * s.ny;
  const unsigned flags = planner == "measure" ? FFTW_MEASURE : FFTW_ESTIMATE;
  {
    std::lock_guard<std::mutex> lock(detail::planner_mutex());
    detail::init_fftw_threads();
    static std::once_flag once;
    std::call_once(once, [] { fftw_mpi_init(); });
  }
  const std::ptrdiff_t alloc = fftw_mpi_local_size_2d_transposed(s.nz, static_cast<std::ptrdiff_t>(s.modes),
                                                                 MPI_COMM_WORLD, &s.local_nz, &s.z0, &s.local_modes,
                                                                 &s.mode0);
  const std::size_t n = std::max<std::size_t>(
      {static_cast<std::size_t>(alloc), static_cast<std::size_t>(s.local_nz) * s.modes,
       static_cast<std::size_t>(s.local_modes) * s.nz, 1});
  s.buf = static_cast<double*>(fftw_malloc(sizeof(double) * n));
  if (!s.buf) throw std::bad_alloc();
  std::fill(s.buf, s.buf + n, 0.0);
  {
    std::lock_guard<std::mutex> lock(detail::planner_mutex());
    fftw_plan_with_nthreads(thread_count());
    s.to_modes = fftw_mpi_plan_transpose(s.nz, static_cast<std::ptrdiff_t>(s.modes), s.buf, s.buf, MPI_COMM_WORLD, flags);
    s.to_planes = fftw_mpi_plan_transpose(static_cast<std::ptrdiff_t>(s.modes), s.nz, s.buf, s.buf, MPI_COMM_WORLD, flags);
  }
  if (!s.to_modes || !s.to_planes) throw Error(ExitCode::kNumerical, "FFTW could not plan the pressure transposes");
  if (s.local_nz > 0)
    s.transforms = std::make_unique<detail::PlaneTransforms>(s.nx, s.ny, static_cast<int>(s.local_nz), axes, flags, s.buf);
  // The scale of a forward–backward pair is the plane transforms' (the same on every rank).
  double norm = 1.0;
  auto axis_norm = [](PoissonAxis axis, int m) { return axis == PoissonAxis::kPeriodic ? double(m) : 2.0 * m; };
  if (s.ny > 1) norm *= axis_norm(axes[1], s.ny);
  if (s.nx > 1) norm *= axis_norm(axes[0], s.nx);
  s.scale = 1.0 / norm;
  if (s.transforms && s.transforms->scale() != s.scale)
    throw std::logic_error("cfd::MpiFftPoisson: the plane transforms' scale differs from the expected one");
  std::fill(s.buf, s.buf + n, 0.0);

  // Thomas factors of this rank's modes, computed as the serial solver computes them.
  const double hz = grid.spacing(2);
  s.a = 1.0 / (hz * hz);
  s.cp.assign(static_cast<std::size_t>(s.local_modes) * s.nz, 0.0);
  s.inv.assign(s.cp.size(), 0.0);
  for (std::ptrdiff_t lm = 0; lm < s.local_modes; ++lm) {
    const std::size_t m = static_cast<std::size_t>(s.mode0 + lm), at = static_cast<std::size_t>(lm) * s.nz;
    if (detail::thomas_factors(grid, axes, static_cast<int>(m % s.nx), static_cast<int>(m / s.nx), s.inv.data() + at,
                               s.cp.data() + at, 1))
      s.pinned = lm;
  }
  // Singular when the null mode exists (a constant is in the kernel): every closure Neumann or periodic.
  int mine = s.pinned >= 0 ? 1 : 0, any = 0;
  MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD);
  s.singular = any != 0;
}

MpiFftPoisson::~MpiFftPoisson() = default;

int MpiFftPoisson::z0() const { return static_cast<int>(impl_->z0); }
int MpiFftPoisson::nz_local() const { return static_cast<int>(impl_->local_nz); }
double* MpiFftPoisson::rhs() { return impl_->buf; }
bool MpiFftPoisson::singular() const { return impl_->singular; }

void MpiFftPoisson::solve() {
  Impl& s = *impl_;
  if (s.transforms) s.transforms->forward();
  fftw_execute(s.to_modes);
  double* d = s.buf;
  const int nz = s.nz;
  if (s.pinned >= 0) {
    // As the serial solver: the null mode's right-hand side made to sum to zero, its first value pinned.
    double* line = d + static_cast<std::size_t>(s.pinned) * nz;
    double sum = 0;
    for (int k = 0; k < nz; ++k) sum += line[k];
    for (int k = 0; k < nz; ++k) line[k] -= sum / nz;
    line[0] = 0.0;
  }
  const double a = s.a, sc = s.scale;
  for (std::ptrdiff_t lm = 0; lm < s.local_modes; ++lm) {
    double* line = d + static_cast<std::size_t>(lm) * nz;
    const double* iv = s.inv.data() + static_cast<std::size_t>(lm) * nz;
    const double* c = s.cp.data() + static_cast<std::size_t>(lm) * nz;
    line[0] = sc * line[0] * iv[0];
    for (int k = 1; k < nz; ++k) line[k] = (sc * line[k] - a * line[k - 1]) * iv[k];
    for (int k = nz - 2; k >= 0; --k) line[k] -= c[k] * line[k + 1];
  }
  if (s.pinned >= 0) {
    double* line = d + static_cast<std::size_t>(s.pinned) * nz;
    double sum = 0;
    for (int k = 0; k < nz; ++k) sum += line[k];
    for (int k = 0; k < nz; ++k) line[k] -= sum / nz;
  }
  fftw_execute(s.to_planes);
  if (s.transforms) s.transforms->backward();
}

}  // namespace idem::cfd
