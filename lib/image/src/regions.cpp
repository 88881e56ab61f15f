// Region adjacency, contact-ratio merging of over-segmented grains (after SPAM's
// detectOverSegmentation) and clean-up; see regions.hpp.
#include "idem/image/regions.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <queue>
#include <unordered_map>

#include "idem/core/check.hpp"
#include "idem/core/interrupt.hpp"

namespace idem::image {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Partial {
  std::vector<std::uint64_t> volume;
  std::vector<std::uint8_t> border;
  std::unordered_map<std::uint64_t, Interface> interfaces;  // (a << 32 | b), a < b
};

std::uint64_t pair_key(std::uint32_t a, std::uint32_t b) {
  return a < b ? (std::uint64_t(a) << 32) | b : (std::uint64_t(b) << 32) | a;
}

}  // namespace

RegionGraph region_graph(const Array3<std::uint32_t>& labels, std::uint32_t max_label, bool with_interfaces) {
  const std::size_t nz = labels.nz(), ny = labels.ny(), nx = labels.nx();
  const std::size_t n_labels = static_cast<std::size_t>(max_label) + 1;
  Partial total = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, nz), Partial{},
      [&](const tbb::blocked_range<std::size_t>& r, Partial p) {
        if (p.volume.empty()) {
          p.volume.assign(n_labels, 0);
          p.border.assign(n_labels, 0);
        }
        for (std::size_t z = r.begin(); z < r.end(); ++z) {
          check_interrupt();
          for (std::size_t y = 0; y < ny; ++y) {
            const std::uint32_t* row = &labels(z, y, 0);
            const bool edge_row = z == 0 || y == 0 || z + 1 == nz || y + 1 == ny;
            for (std::size_t x = 0; x < nx; ++x) {
              const std::uint32_t a = row[x];
              IDEM_ASSERT(a <= max_label);
              ++p.volume[a];
              if (!a) continue;
              if (edge_row || x == 0 || x + 1 == nx) p.border[a] = 1;
              if (!with_interfaces) continue;
              // The 6 face neighbours; the forward three own the shared faces, so each face is
              // counted once, and each distinct other label counts this voxel once.
              const std::uint32_t nbr[6] = {x + 1 < nx ? row[x + 1] : 0u,
                                            y + 1 < ny ? labels(z, y + 1, x) : 0u,
                                            z + 1 < nz ? labels(z + 1, y, x) : 0u,
                                            x > 0 ? row[x - 1] : 0u,
                                            y > 0 ? labels(z, y - 1, x) : 0u,
                                            z > 0 ? labels(z - 1, y, x) : 0u};
              for (int k = 0; k < 6; ++k) {
                const std::uint32_t b = nbr[k];
                if (!b || b == a) continue;
                Interface& f = p.interfaces[pair_key(a, b)];
                if (k < 3) ++f.faces;
                bool first = true;
                for (int j = 0; j < k; ++j) first = first && nbr[j] != b;
                if (first) ++f.voxels;
              }
            }
          }
        }
        return p;
      },
      [&](Partial a, const Partial& b) {
        if (a.volume.empty()) return b;
        if (b.volume.empty()) return a;
        for (std::size_t i = 0; i < n_labels; ++i) {
          a.volume[i] += b.volume[i];
          a.border[i] |= b.border[i];
        }
        for (const auto& [k, f] : b.interfaces) {
          Interface& t = a.interfaces[k];
          t.faces += f.faces;
          t.voxels += f.voxels;
        }
        return a;
      });
  RegionGraph g;
  g.volume = total.volume.empty() ? std::vector<std::uint64_t>(n_labels, 0) : std::move(total.volume);
  g.on_border = total.border.empty() ? std::vector<std::uint8_t>(n_labels, 0) : std::move(total.border);
  g.interfaces.reserve(total.interfaces.size());
  for (const auto& [k, f] : total.interfaces)
    g.interfaces.push_back({{static_cast<std::uint32_t>(k >> 32), static_cast<std::uint32_t>(k & 0xffffffffu)}, f});
  std::sort(g.interfaces.begin(), g.interfaces.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });
  return g;
}

double interface_area(const Interface& f) {
  return std::sqrt(static_cast<double>(f.faces) * static_cast<double>(f.voxels) / 2.0);
}

double contact_ratio(const Interface& f, std::uint64_t smaller_volume) {
  if (smaller_volume == 0) return 0.0;
  const double area = interface_area(f);
  const double r = std::cbrt(3.0 * static_cast<double>(smaller_volume) / (4.0 * kPi));
  return area / (kPi * r * r);
}

std::uint32_t merge_over_segmented(Array3<std::uint32_t>& labels, std::uint32_t max_label, double min_ratio) {
  if (!(min_ratio > 0)) return 0;
  const RegionGraph g = region_graph(labels, max_label);
  const std::size_t n = static_cast<std::size_t>(max_label) + 1;
  std::vector<std::uint64_t> volume = g.volume;
  // Ordered maps: the merge visits neighbours in id order, so ties resolve the same way always.
  std::vector<std::map<std::uint32_t, Interface>> adjacent(n);
  for (const auto& [ab, f] : g.interfaces) {
    adjacent[ab.first][ab.second] = f;
    adjacent[ab.second][ab.first] = f;
  }
  std::vector<std::uint32_t> parent(n), version(n, 0);
  std::iota(parent.begin(), parent.end(), 0u);

  struct Candidate {
    double ratio;
    std::uint32_t a, b;    // a < b, both roots when pushed
    std::uint32_t va, vb;  // their versions then
  };
  // Highest ratio first; equal ratios by (a, b) ascending: a total order, hence determinism.
  auto lower = [](const Candidate& x, const Candidate& y) {
    if (x.ratio != y.ratio) return x.ratio < y.ratio;
    if (x.a != y.a) return x.a > y.a;
    return x.b > y.b;
  };
  std::priority_queue<Candidate, std::vector<Candidate>, decltype(lower)> heap(lower);
  auto consider = [&](std::uint32_t a, std::uint32_t b, const Interface& f) {
    const double r = contact_ratio(f, std::min(volume[a], volume[b]));
    if (r >= min_ratio) {
      if (a > b) std::swap(a, b);
      heap.push({r, a, b, version[a], version[b]});
    }
  };
  for (const auto& [ab, f] : g.interfaces) consider(ab.first, ab.second, f);

  std::uint32_t merges = 0;
  while (!heap.empty()) {
    const Candidate c = heap.top();
    heap.pop();
    if (parent[c.a] != c.a || parent[c.b] != c.b || version[c.a] != c.va || version[c.b] != c.vb) continue;
    if ((merges & 0x3ff) == 0) check_interrupt();
    // b joins a: its volume and its interfaces with third labels add to a's. (A voxel of a
    // third label m touching both a and b is then counted twice in B_am: a slight overestimate
    // along the seam, where a and b meet m.)
    const std::uint32_t a = c.a, b = c.b;
    parent[b] = a;
    volume[a] += volume[b];
    for (const auto& [m, f] : adjacent[b]) {
      if (m == a) continue;
      Interface& am = adjacent[a][m];
      am.faces += f.faces;
      am.voxels += f.voxels;
      adjacent[m].erase(b);
      adjacent[m][a] = am;
    }
    adjacent[a].erase(b);
    adjacent[b].clear();
    ++version[a];
    ++merges;
    for (const auto& [m, f] : adjacent[a]) consider(a, m, f);
  }
  if (merges == 0) return 0;
  std::vector<std::uint32_t> root(n);
  for (std::size_t l = 0; l < n; ++l) {
    std::uint32_t r = static_cast<std::uint32_t>(l);
    while (parent[r] != r) r = parent[r];
    root[l] = r;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, labels.size(), 1 << 16), [&](const auto& r) {
    std::uint32_t* lab = labels.data();
    for (std::size_t i = r.begin(); i < r.end(); ++i) lab[i] = root[lab[i]];
  });
  return merges;
}

CleanupCounts drop_and_relabel(Array3<std::uint32_t>& labels, std::uint32_t max_label, std::uint64_t min_voxels,
                               bool drop_border) {
  const RegionGraph g = region_graph(labels, max_label, false);
  CleanupCounts counts;
  constexpr std::uint32_t kUnseen = 0xffffffffu;
  std::vector<std::uint32_t> renumber(static_cast<std::size_t>(max_label) + 1, kUnseen);
  renumber[0] = 0;
  for (std::uint32_t l = 1; l <= max_label; ++l) {
    if (g.volume[l] == 0) continue;
    if (g.volume[l] < min_voxels) {
      renumber[l] = 0;
      ++counts.dropped_small;
    } else if (drop_border && g.on_border[l]) {
      renumber[l] = 0;
      ++counts.dropped_border;
    }
  }
  // Consecutive ids in raster order of each grain's first voxel: one sequential pass.
  std::uint32_t next = 0;
  std::uint32_t* lab = labels.data();
  for (std::size_t i = 0; i < labels.size(); ++i) {
    std::uint32_t& r = renumber[lab[i]];
    if (r == kUnseen) r = ++next;
    lab[i] = r;
  }
  counts.kept = next;
  return counts;
}

}  // namespace idem::image
