// The DEM decomposed into blocks by recursive bisection (domain.hpp).
#include "idem/dem/domain.hpp"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "idem/core/error.hpp"
#include "idem/core/mpi_env.hpp"
#include "idem/core/strings.hpp"
#include "idem/core/timer.hpp"

namespace idem::dem {

namespace {

constexpr int kState = 13;  // position 3, orientation 4 (w x y z), velocity 3, body momentum 3
constexpr int kHaloTag = 8101;

void pack_state(const Grain& g, double* s) {
  s[0] = g.position.x(), s[1] = g.position.y(), s[2] = g.position.z();
  s[3] = g.orientation.w(), s[4] = g.orientation.x(), s[5] = g.orientation.y(), s[6] = g.orientation.z();
  s[7] = g.velocity.x(), s[8] = g.velocity.y(), s[9] = g.velocity.z();
  s[10] = g.body_momentum.x(), s[11] = g.body_momentum.y(), s[12] = g.body_momentum.z();
}

void unpack_state(const double* s, Grain& g) {
  g.position = {s[0], s[1], s[2]};
  g.orientation = Eigen::Quaterniond(s[3], s[4], s[5], s[6]);
  g.velocity = {s[7], s[8], s[9]};
  g.body_momentum = {s[10], s[11], s[12]};
  g.update_derived();
}

// A byte buffer for the mixed records of a migration.
struct Bytes {
  std::vector<char> data;
  template <class T>
  void put(const T& v) {
    const size_t at = data.size();
    data.resize(at + sizeof(T));
    std::memcpy(data.data() + at, &v, sizeof(T));
  }
  void put(const double* v, size_t n) {
    const size_t at = data.size();
    data.resize(at + n * sizeof(double));
    std::memcpy(data.data() + at, v, n * sizeof(double));
  }
};

struct Reader {
  const char* p;
  const char* end;
  template <class T>
  T get() {
    if (p + sizeof(T) > end) throw std::runtime_error("domain: truncated migration record");
    T v;
    std::memcpy(&v, p, sizeof(T));
    p += sizeof(T);
    return v;
  }
};

// Personalised all-to-all of byte buffers: counts first, then the data.
std::vector<char> alltoallv(const std::vector<std::vector<char>>& out, int size, std::vector<int>& recv_counts,
                            std::vector<int>& recv_displs, std::int64_t& bytes_sent) {
  std::vector<int> send_counts(size), send_displs(size);
  std::vector<char> send;
  for (int r = 0; r < size; ++r) {
    send_displs[r] = static_cast<int>(send.size());
    send_counts[r] = static_cast<int>(out[r].size());
    send.insert(send.end(), out[r].begin(), out[r].end());
  }
  bytes_sent += static_cast<std::int64_t>(send.size());
  recv_counts.assign(size, 0);
  MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  recv_displs.assign(size, 0);
  int total = 0;
  for (int r = 0; r < size; ++r) {
    recv_displs[r] = total;
    total += recv_counts[r];
  }
  std::vector<char> recv(std::max(total, 1));
  MPI_Alltoallv(send.data(), send_counts.data(), send_displs.data(), MPI_BYTE, recv.data(), recv_counts.data(),
                recv_displs.data(), MPI_BYTE, MPI_COMM_WORLD);
  recv.resize(total);
  return recv;
}

int pair_grain_b(std::uint64_t key) { return static_cast<int>(static_cast<std::uint32_t>(key & 0xffffffffu)); }
int pair_grain_a(std::uint64_t key) { return static_cast<int>(key >> 32); }

}  // namespace

Domain::Domain(int grains) : n_(grains) {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) throw std::logic_error("dem::Domain: MPI is not initialised");
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  if (size_ > grains)
    throw ConfigError(cat("simulate: ", size_, " MPI ranks for ", grains,
                          " grains; a decomposed run needs at least one grain per rank (use fewer ranks)"));
  role_.assign(n_, kNone);
  send_.assign(size_, {});
  recv_.assign(size_, {});
}

int Domain::owner_of(const Eigen::Vector3d& x) const {
  int node = 0;
  while (tree_[node].axis >= 0) node = x[tree_[node].axis] < tree_[node].at ? tree_[node].low : tree_[node].high;
  return tree_[node].rank;
}

void Domain::ranks_near(const Eigen::Vector3d& x, double reach, int node, std::vector<int>& out) const {
  const Node& n = tree_[node];
  if (n.axis < 0) {
    out.push_back(n.rank);
    return;
  }
  if (x[n.axis] - reach < n.at) ranks_near(x, reach, n.low, out);
  if (x[n.axis] + reach >= n.at) ranks_near(x, reach, n.high, out);
}

int Domain::build(std::vector<Weighted>& points, std::size_t begin, std::size_t end, int r0, int r1) {
  const int self = static_cast<int>(tree_.size());
  tree_.emplace_back();
  if (r1 - r0 == 1) {
    tree_[self].rank = r0;
    return self;
  }
  // Across the longest extent of these centres (the lowest axis on a tie), at the quantile of
  // the low half's share of the ranks.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t i = begin; i < end; ++i) {
    lo = lo.cwiseMin(points[i].x);
    hi = hi.cwiseMax(points[i].x);
  }
  int axis = -1;
  for (int a = 0; a < 3; ++a)
    if (cut_axes[a] && (axis < 0 || hi[a] - lo[a] > hi[axis] - lo[axis])) axis = a;
  if (axis < 0) throw std::logic_error("dem::Domain: no axis to cut across");
  const int ranks = r1 - r0, low_ranks = ranks / 2;
  const std::size_t n = end - begin;
  std::stable_sort(points.begin() + begin, points.begin() + end,
                   [axis](const Weighted& p, const Weighted& q) { return p.x[axis] < q.x[axis]; });
  double at;
  if (n >= 2) {
    // The first k grains carry the low ranks' share of the work (at least one grain each side).
    double total = 0;
    for (std::size_t i = begin; i < end; ++i) total += points[i].w;
    const double share = total * low_ranks / ranks;
    std::size_t k = 0;
    double sum = 0;
    while (k < n && sum + 0.5 * points[begin + k].w < share) sum += points[begin + k++].w;
    k = std::clamp<std::size_t>(k, 1, n - 1);
    at = 0.5 * (points[begin + k - 1].x[axis] + points[begin + k].x[axis]);
  } else {
    at = n == 1 ? points[begin].x[axis] : 0.0;
  }
  // The points below the cut go low (those equal to it go high, as owner_of sends them).
  const std::size_t split = static_cast<std::size_t>(
      std::partition_point(points.begin() + begin, points.begin() + end,
                           [&](const Weighted& p) { return p.x[axis] < at; }) -
      points.begin());
  tree_[self].axis = axis;
  tree_[self].at = at;
  const int low = build(points, begin, split, r0, r0 + low_ranks);
  const int high = build(points, split, end, r0 + low_ranks, r1);
  tree_[self].low = low;
  tree_[self].high = high;
  return self;
}

void Domain::build_tree(std::vector<Weighted> points) {
  // The same order on every rank whatever order the points came in, so the same tree.
  std::sort(points.begin(), points.end(), [](const Weighted& p, const Weighted& q) {
    if (p.x != q.x) return std::lexicographical_compare(p.x.data(), p.x.data() + 3, q.x.data(), q.x.data() + 3);
    return p.w < q.w;
  });
  tree_.clear();
  build(points, 0, points.size(), 0, size_);
}

std::string Domain::describe_cuts() const {
  std::vector<std::string> cuts;
  for (const Node& n : tree_)
    if (n.axis >= 0) cuts.push_back(cat("xyz"[n.axis], " = ", n.at, " m"));
  return cuts.empty() ? std::string("none") : join(cuts);
}

void Domain::set_roles(const std::vector<int>& owned, const std::vector<int>& ghosts) {
  std::fill(role_.begin(), role_.end(), kNone);
  owned_ = owned;
  std::sort(owned_.begin(), owned_.end());
  for (int i : owned_) role_[i] = kOwned;
  for (int i : ghosts)
    if (role_[i] == kNone) role_[i] = kGhost;
  local_.clear();
  for (int i = 0; i < n_; ++i)
    if (role_[i] != kNone) local_.push_back(i);
}

void Domain::begin(const System& sys) {
  if (static_cast<int>(sys.grains.size()) != n_) throw std::logic_error("dem::Domain: grain count changed");
  std::vector<Weighted> x(n_);
  for (int i = 0; i < n_; ++i) x[i] = {sys.grains[i].position, 1.0};
  build_tree(x);
  std::vector<int> owned;
  for (int i = 0; i < n_; ++i)
    if (owner_of(sys.grains[i].position) == rank_) owned.push_back(i);
  for (auto& s : send_) s.clear();
  for (auto& r : recv_) r.clear();
  set_roles(owned, {});
}

void Domain::exchange(System& sys, std::vector<PairHistory>& history, double cutoff, const std::vector<double>* work) {
  Timer timer;
  ++stats_.exchanges;
  // Rebalancing: the blocks re-cut from every grain's centre and work.
  auto weight = [&](int i) { return work && (*work)[i] > 0 ? (*work)[i] : 1.0; };
  double load = 0, most = 0, total_load = 0;
  for (int i : owned_) load += weight(i);
  MPI_Allreduce(&load, &most, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  MPI_Allreduce(&load, &total_load, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  if (size_ > 1 && most > (1.0 + rebalance_tolerance) * total_load / size_) {
    std::vector<double> x;
    for (int i : owned_) {
      x.insert(x.end(), sys.grains[i].position.data(), sys.grains[i].position.data() + 3);
      x.push_back(weight(i));
    }
    const std::vector<double> all = mpi::gather_ranks(x, true);
    const int total = static_cast<int>(all.size());
    std::vector<Weighted> points(total / 4);
    for (int k = 0; k < total / 4; ++k)
      points[k] = {Eigen::Vector3d(all[4 * k], all[4 * k + 1], all[4 * k + 2]), all[4 * k + 3]};
    build_tree(std::move(points));  // sorted inside: the same tree on every rank
    ++stats_.rebalances;
  }

  // Migration: grains whose centre is now in another block, with every shear history they are in.
  std::vector<std::vector<char>> out(size_);
  std::vector<int> owned;
  std::vector<std::vector<const PairHistory*>> by_grain;  // histories of each leaving grain
  std::vector<double> s(kState);
  for (int i : owned_) {
    const int dest = owner_of(sys.grains[i].position);
    if (dest == rank_) {
      owned.push_back(i);
      continue;
    }
    Bytes b;
    b.put<std::int32_t>(i);
    pack_state(sys.grains[i], s.data());
    b.put(s.data(), kState);
    std::vector<const PairHistory*> hs;
    for (const PairHistory& h : history)
      if (pair_grain_a(h.key) == i || pair_grain_b(h.key) == i) hs.push_back(&h);
    b.put<std::int32_t>(static_cast<std::int32_t>(hs.size()));
    for (const PairHistory* h : hs) {
      b.put<std::uint64_t>(h->key);
      b.put<std::int32_t>(static_cast<std::int32_t>(h->entries.size()));
      for (const ShearEntry& e : h->entries) {
        b.put<std::uint32_t>(e.node);
        b.put(e.force, 3);
      }
    }
    out[dest].insert(out[dest].end(), b.data.begin(), b.data.end());
    ++stats_.migrated;
  }
  std::vector<int> counts, displs;
  std::vector<char> in = alltoallv(out, size_, counts, displs, stats_.exchange_bytes);
  std::vector<PairHistory> arrived;
  Reader rd{in.data(), in.data() + in.size()};
  while (rd.p < rd.end) {
    const int i = rd.get<std::int32_t>();
    for (int k = 0; k < kState; ++k) s[k] = rd.get<double>();
    unpack_state(s.data(), sys.grains[i]);
    owned.push_back(i);
    const int nh = rd.get<std::int32_t>();
    for (int h = 0; h < nh; ++h) {
      PairHistory ph;
      ph.key = rd.get<std::uint64_t>();
      const int ne = rd.get<std::int32_t>();
      ph.entries.resize(ne);
      for (auto& e : ph.entries) {
        e.node = rd.get<std::uint32_t>();
        for (double& f : e.force) f = rd.get<double>();
      }
      arrived.push_back(std::move(ph));
    }
  }
  if (!arrived.empty()) {
    // A pair evaluated on both sides of a boundary has the same history on both: keep one.
    for (auto& h : arrived) history.push_back(std::move(h));
    std::stable_sort(history.begin(), history.end(),
                     [](const PairHistory& a, const PairHistory& b) { return a.key < b.key; });
    history.erase(std::unique(history.begin(), history.end(),
                              [](const PairHistory& a, const PairHistory& b) { return a.key == b.key; }),
                  history.end());
  }

  // Ghost lists: every owned grain within the cut-off of another block goes there.
  for (auto& v : send_) v.clear();
  for (auto& v : out) v.clear();
  const double reach = cutoff * (1 + 1e-9);
  std::sort(owned.begin(), owned.end());
  std::vector<int> near;
  for (int i : owned) {
    near.clear();
    ranks_near(sys.grains[i].position, reach, 0, near);
    for (int r : near) {
      if (r == rank_) continue;
      send_[r].push_back(i);
      Bytes b;
      b.put<std::int32_t>(i);
      pack_state(sys.grains[i], s.data());
      b.put(s.data(), kState);
      out[r].insert(out[r].end(), b.data.begin(), b.data.end());
    }
  }
  in = alltoallv(out, size_, counts, displs, stats_.exchange_bytes);
  std::vector<int> ghosts;
  const size_t record = sizeof(std::int32_t) + kState * sizeof(double);
  for (int r = 0; r < size_; ++r) {
    recv_[r].clear();
    Reader g{in.data() + displs[r], in.data() + displs[r] + counts[r]};
    if (counts[r] % record) throw std::runtime_error("domain: ghost records of a wrong size");
    while (g.p < g.end) {
      const int i = g.get<std::int32_t>();
      for (int k = 0; k < kState; ++k) s[k] = g.get<double>();
      unpack_state(s.data(), sys.grains[i]);
      recv_[r].push_back(i);
      ghosts.push_back(i);
    }
  }
  set_roles(owned, ghosts);
  stats_.seconds_exchange += timer.seconds();
}

void Domain::update_ghosts(System& sys) {
  if (size_ == 1) return;
  Timer timer;
  std::vector<MPI_Request> req;
  std::vector<std::vector<double>> sendbuf(size_), recvbuf(size_);
  for (int r = 0; r < size_; ++r) {
    if (recv_[r].empty()) continue;
    recvbuf[r].resize(recv_[r].size() * kState);
    req.emplace_back();
    MPI_Irecv(recvbuf[r].data(), static_cast<int>(recvbuf[r].size()), MPI_DOUBLE, r, kHaloTag, MPI_COMM_WORLD,
              &req.back());
  }
  for (int r = 0; r < size_; ++r) {
    if (send_[r].empty()) continue;
    auto& b = sendbuf[r];
    b.resize(send_[r].size() * kState);
    for (size_t k = 0; k < send_[r].size(); ++k) pack_state(sys.grains[send_[r][k]], b.data() + k * kState);
    req.emplace_back();
    MPI_Isend(b.data(), static_cast<int>(b.size()), MPI_DOUBLE, r, kHaloTag, MPI_COMM_WORLD, &req.back());
    ++stats_.halo_messages;
    stats_.halo_bytes += static_cast<std::int64_t>(b.size() * sizeof(double));
  }
  MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE);
  for (int r = 0; r < size_; ++r)
    for (size_t k = 0; k < recv_[r].size(); ++k) unpack_state(recvbuf[r].data() + k * kState, sys.grains[recv_[r][k]]);
  stats_.seconds_halo += timer.seconds();
}

namespace {
std::vector<double> owned_rows(const System& sys, const std::vector<int>& owned) {
  std::vector<double> rows(owned.size() * (kState + 1));
  for (size_t k = 0; k < owned.size(); ++k) {
    rows[k * (kState + 1)] = owned[k];
    pack_state(sys.grains[owned[k]], rows.data() + k * (kState + 1) + 1);
  }
  return rows;
}
}  // namespace

void Domain::gather_to_root(System& sys) {
  Timer timer;
  const std::vector<double> all = mpi::gather_ranks(owned_rows(sys, owned_), false);
  if (root()) {
    const int total = static_cast<int>(all.size());
    if (total != n_ * (kState + 1))
      throw std::logic_error(cat("dem::Domain: ", total / (kState + 1), " grains owned over the ranks, the system has ", n_));
    for (int at = 0; at < total; at += kState + 1)
      unpack_state(all.data() + at + 1, sys.grains[static_cast<size_t>(all[at])]);
  }
  stats_.seconds_reduce += timer.seconds();
}

void Domain::gather_all(System& sys) {
  const std::vector<double> all = mpi::gather_ranks(owned_rows(sys, owned_), true);
  for (std::size_t at = 0; at + kState + 1 <= all.size(); at += kState + 1)
    unpack_state(all.data() + at + 1, sys.grains[static_cast<size_t>(all[at])]);
}

void Domain::gather_histories(std::vector<PairHistory>& history) const {
  Bytes b;
  for (const PairHistory& h : history) {
    b.put<std::uint64_t>(h.key);
    b.put<std::int32_t>(static_cast<std::int32_t>(h.entries.size()));
    for (const ShearEntry& e : h.entries) {
      b.put<std::uint32_t>(e.node);
      b.put(e.force, 3);
    }
  }
  const std::vector<char> all = mpi::gather_ranks(b.data, false);
  if (!root()) return;
  history.clear();
  Reader rd{all.data(), all.data() + all.size()};
  while (rd.p < rd.end) {
    PairHistory ph;
    ph.key = rd.get<std::uint64_t>();
    ph.entries.resize(rd.get<std::int32_t>());
    for (auto& e : ph.entries) {
      e.node = rd.get<std::uint32_t>();
      for (double& f : e.force) f = rd.get<double>();
    }
    history.push_back(std::move(ph));
  }
  std::stable_sort(history.begin(), history.end(), [](const PairHistory& x, const PairHistory& y) { return x.key < y.key; });
  history.erase(std::unique(history.begin(), history.end(),
                            [](const PairHistory& x, const PairHistory& y) { return x.key == y.key; }),
                history.end());
}

bool Domain::any(bool v) const {
  int in = v ? 1 : 0, out = 0;
  MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD);
  return out != 0;
}

void Domain::reduce_sum(double* v, int n) const {
  Timer timer;
  std::vector<double> out(n);
  MPI_Reduce(v, out.data(), n, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
  if (root()) std::copy(out.begin(), out.end(), v);
  MPI_Bcast(v, n, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  const_cast<DomainStats&>(stats_).seconds_reduce += timer.seconds();
}

void Domain::reduce_max(double& value, int& tag1, int& tag2) const {
  const double mine[3] = {value, static_cast<double>(tag1), static_cast<double>(tag2)};
  std::vector<double> all(3 * size_);
  MPI_Allgather(mine, 3, MPI_DOUBLE, all.data(), 3, MPI_DOUBLE, MPI_COMM_WORLD);
  int best = 0;
  for (int r = 1; r < size_; ++r)
    if (all[3 * r] > all[3 * best]) best = r;
  value = all[3 * best];
  tag1 = static_cast<int>(all[3 * best + 1]);
  tag2 = static_cast<int>(all[3 * best + 2]);
}

std::string Domain::broadcast(const std::string& text, int from) const {
  int n = static_cast<int>(text.size());
  MPI_Bcast(&n, 1, MPI_INT, from, MPI_COMM_WORLD);
  std::string s = rank_ == from ? text : std::string(n, '\0');
  MPI_Bcast(s.data(), n, MPI_CHAR, from, MPI_COMM_WORLD);
  return s;
}

}  // namespace idem::dem
