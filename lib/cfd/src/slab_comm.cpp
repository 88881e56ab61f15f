// The slab communicator of slab_comm.hpp.
#include "slab_comm.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "idem/core/mpi_env.hpp"
#include "idem/core/timer.hpp"

namespace idem::cfd::detail {

namespace {
constexpr int tag(SlabComm::Tag t) { return static_cast<int>(t); }
}  // namespace

SlabComm::Place SlabComm::world() {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) throw std::logic_error("cfd::FluidSolver: kSlabs without MPI initialised");
  Place p;
  MPI_Comm_rank(MPI_COMM_WORLD, &p.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &p.ranks);
  return p;
}

SlabComm::SlabComm(Place place, int plane_begin, int plane_end, int planes, FluidTimes& times)
    : rank_(place.rank), ranks_(place.ranks), kb_(plane_begin), ke_(plane_end), nz_(planes), times_(&times) {
  if (ranks_ == 1) return;
  MPI_Comm_dup(MPI_COMM_WORLD, &comm_);
  below_ = rank_ > 0 ? rank_ - 1 : MPI_PROC_NULL;
  above_ = rank_ < ranks_ - 1 ? rank_ + 1 : MPI_PROC_NULL;
}

SlabComm::~SlabComm() {
  if (comm_ == MPI_COMM_NULL) return;
  int finalised = 0;
  MPI_Finalized(&finalised);
  if (!finalised) MPI_Comm_free(&comm_);
}

void SlabComm::halo(Field& f) const {
  if (ranks_ == 1) return;
  const Timer timer;
  const int count = static_cast<int>(f.plane_size());
  // My first plane to the rank below (its plane ke), its last plane into my plane kb − 1; and
  // the mirror.
  MPI_Sendrecv(f.plane(kb_), count, MPI_DOUBLE, below_, tag(Tag::kHaloDown), f.plane(ke_), count, MPI_DOUBLE, above_,
               tag(Tag::kHaloDown), comm_, MPI_STATUS_IGNORE);
  MPI_Sendrecv(f.plane(ke_ - 1), count, MPI_DOUBLE, above_, tag(Tag::kHaloUp), f.plane(kb_ - 1), count, MPI_DOUBLE,
               below_, tag(Tag::kHaloUp), comm_, MPI_STATUS_IGNORE);
  times_->halo += timer.seconds();
}

int SlabComm::min_over_ranks(int v) const {
  if (ranks_ == 1) return v;
  MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_INT, MPI_MIN, comm_);
  return v;
}

void SlabComm::reduce_max(double* v, int n) const {
  if (ranks_ == 1) return;
  // A NaN anywhere is the result (nan_max); MPI_MAX would drop it, so it travels as a flag.
  std::vector<double> buf(2 * n);
  for (int q = 0; q < n; ++q) {
    const bool nan = v[q] != v[q];
    buf[q] = nan ? -std::numeric_limits<double>::infinity() : v[q];
    buf[n + q] = nan ? 1.0 : 0.0;
  }
  const Timer timer;
  MPI_Allreduce(MPI_IN_PLACE, buf.data(), 2 * n, MPI_DOUBLE, MPI_MAX, comm_);
  times_->reduce += timer.seconds();
  for (int q = 0; q < n; ++q) v[q] = buf[n + q] > 0 ? std::numeric_limits<double>::quiet_NaN() : buf[q];
}

double SlabComm::ordered_sum(const std::vector<double>& planes) const {
  const std::vector<double>* all = &planes;
  std::vector<double> gathered;
  if (ranks_ > 1) {
    const Timer timer;
    gathered = mpi::gather_ranks(planes, true);
    all = &gathered;
    times_->reduce += timer.seconds();
  }
  double s = 0;
  for (double v : *all) s += v;
  return s;
}

std::vector<double> SlabComm::gather_field(const Field& f) const {
  if (ranks_ == 1) return std::vector<double>(f.data(), f.data() + f.size());
  // Rank r sends its planes [kb, ke), rank 0 also plane −1, the last rank also n_z and n_z + 1:
  // together the serial layout's planes −1 … n_z + 1 in order.
  const int first = kb_ == 0 ? kb_ - 1 : kb_, last = ke_ == nz_ ? ke_ + 2 : ke_;
  return mpi::gather_ranks(f.plane(first), static_cast<std::size_t>(last - first) * f.plane_size(), false);
}

void SlabComm::gather_cells(std::vector<double>& local, std::size_t per_cell, std::size_t cells) const {
  if (ranks_ == 1) return;
  local = mpi::gather_ranks(local, false);
  if (rank_ == 0 && local.size() != cells * per_cell)
    throw std::logic_error("cfd::FluidSolver::gather_cells: the ranks' planes do not make the grid");
}

void SlabComm::solve_z_lines(const LineFactors& f, Field& d, const std::array<int, 3>& lo,
                             const std::array<int, 3>& hi) const {
  // Row i of a line is plane lo[2] + i; this rank holds the rows [i0, i1).
  const int n = f.n;
  const int width = hi[0] - lo[0];
  const bool high_end = ke_ == nz_;
  const int k_first = std::max(kb_, lo[2]), k_last = std::min(high_end ? lo[2] + n : ke_, lo[2] + n);
  const int i0 = k_first - lo[2], i1 = k_last - lo[2];
  if (width <= 0 || hi[1] <= lo[1]) return;
  const bool has_below = below_ != MPI_PROC_NULL, has_above = above_ != MPI_PROC_NULL;
  const std::ptrdiff_t s = d.stride(2);
  auto row = [&](int q, int i) { return d.data() + d.index(lo[0], q, lo[2] + i); };
  std::vector<MPI_Request> sent;
  for (int q = lo[1]; q < hi[1]; ++q) {
    if (has_below)
      MPI_Recv(row(q, i0 - 1), width, MPI_DOUBLE, below_, tag(Tag::kLinesForward), comm_, MPI_STATUS_IGNORE);
    int i = i0;
    if (i == 0) {
      double* r0 = row(q, 0);
      for (int x = 0; x < width; ++x) r0[x] *= f.inv[0];
      ++i;
    }
    for (; i < i1; ++i) {
      double* r = row(q, i);
      const double* prev = r - s;
      const double l = f.lower[i], iv = f.inv[i];
      for (int x = 0; x < width; ++x) r[x] = (r[x] - l * prev[x]) * iv;
    }
    if (has_above) {
      sent.emplace_back();
      MPI_Isend(row(q, i1 - 1), width, MPI_DOUBLE, above_, tag(Tag::kLinesForward), comm_, &sent.back());
    }
  }
  MPI_Waitall(static_cast<int>(sent.size()), sent.data(), MPI_STATUSES_IGNORE);  // the rows sent are swept next
  sent.clear();
  for (int q = lo[1]; q < hi[1]; ++q) {
    if (has_above)
      MPI_Recv(row(q, i1), width, MPI_DOUBLE, above_, tag(Tag::kLinesBackward), comm_, MPI_STATUS_IGNORE);
    for (int i = std::min(i1 - 1, n - 2); i >= i0; --i) {
      double* r = row(q, i);
      const double* next = r + s;
      const double c = f.cp[i];
      for (int x = 0; x < width; ++x) r[x] -= c * next[x];
    }
    if (has_below) {
      sent.emplace_back();
      MPI_Isend(row(q, i0), width, MPI_DOUBLE, below_, tag(Tag::kLinesBackward), comm_, &sent.back());
    }
  }
  MPI_Waitall(static_cast<int>(sent.size()), sent.data(), MPI_STATUSES_IGNORE);
}

}  // namespace idem::cfd::detail
