// h-maxima markers (Vincent 1993 hybrid reconstruction) and Meyer's priority-flood watershed;
// see watershed.hpp for the method and its references.
#include "idem/image/watershed.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <stdexcept>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "idem/core/interrupt.hpp"
#include "idem/core/progress.hpp"
#include "neighbourhood.hpp"

namespace idem::image {

namespace {

// Reconstruction by dilation of `r` (the marker, r <= g) under the mask `g`, over the voxels
// where g > 0; `r` holds the result on return. Vincent (1993), hybrid algorithm: the two scans
// propagate most values, the FIFO only what runs against both scan directions.
template <class Index>
void reconstruct_by_dilation(Array3<float>& r_arr, const Array3<float>& g_arr, const detail::Neighbourhood& nb) {
  const std::size_t nz = g_arr.nz(), ny = g_arr.ny(), nx = g_arr.nx();
  float* r = r_arr.data();
  const float* g = g_arr.data();
  Progress progress("markers", static_cast<std::int64_t>(2 * nz), "slices");
  for (std::size_t z = 0; z < nz; ++z) {
    progress.advance();
    for (std::size_t y = 0; y < ny; ++y)
      for (std::size_t x = 0; x < nx; ++x) {
        const std::size_t i = g_arr.index(z, y, x);
        if (!(g[i] > 0)) continue;
        float v = r[i];
        nb.visit(nb.before(), z, y, x, i, [&](std::size_t j) {
          if (g[j] > 0 && r[j] > v) v = r[j];
        });
        r[i] = std::min(v, g[i]);
      }
  }
  std::deque<Index> fifo;
  for (std::size_t z = nz; z-- > 0;) {
    progress.advance();
    for (std::size_t y = ny; y-- > 0;)
      for (std::size_t x = nx; x-- > 0;) {
        const std::size_t i = g_arr.index(z, y, x);
        if (!(g[i] > 0)) continue;
        float v = r[i];
        nb.visit(nb.after(), z, y, x, i, [&](std::size_t j) {
          if (g[j] > 0 && r[j] > v) v = r[j];
        });
        v = std::min(v, g[i]);
        r[i] = v;
        bool push = false;
        nb.visit(nb.after(), z, y, x, i, [&](std::size_t j) {
          if (g[j] > 0 && r[j] < v && r[j] < g[j]) push = true;
        });
        if (push) fifo.push_back(static_cast<Index>(i));
      }
  }
  std::size_t popped = 0;
  while (!fifo.empty()) {
    const std::size_t i = fifo.front();
    fifo.pop_front();
    if ((++popped & 0xffff) == 0) check_interrupt();
    const float v = r[i];
    nb.visit(i, [&](std::size_t j) {
      if (g[j] > 0 && r[j] < v && r[j] != g[j]) {
        r[j] = std::min(v, g[j]);
        fifo.push_back(static_cast<Index>(j));
      }
    });
  }
}

// Marks `mark` in `labels` every voxel whose value is below that of a neighbour (pore voxels
// hold -inf in `r`, so they never count as higher). A vectorisable max filter, slice by slice
// and parallel over slices (the result is a pure function of `r`): the regional maxima are then
// looked for only among the few voxels left, which is what makes that search cheap.
void mark_below_a_neighbour(const Array3<float>& r_arr, int connectivity, Array3<std::uint32_t>& labels,
                            std::uint32_t mark) {
  const std::size_t nz = r_arr.nz(), ny = r_arr.ny(), nx = r_arr.nx(), plane = ny * nx;
  const float* r = r_arr.data();
  std::uint32_t* lab = labels.data();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nz), [&](const tbb::blocked_range<std::size_t>& range) {
    std::vector<float> along_x(plane), in_plane(plane), box(plane);
    // The in-plane maximum over the 3x3 square (26-connectivity) or the 5-point cross (6).
    auto plane_max = [&](std::size_t z, std::vector<float>& out) {
      const float* s = r + z * plane;
      for (std::size_t y = 0; y < ny; ++y) {
        const float* row = s + y * nx;
        float* ax = &along_x[y * nx];
        for (std::size_t x = 0; x < nx; ++x) {
          float m = row[x];
          if (x > 0) m = std::max(m, row[x - 1]);
          if (x + 1 < nx) m = std::max(m, row[x + 1]);
          ax[x] = m;
        }
      }
      // Rows above and below: their own 3-wide maxima (square) or their centre values (cross).
      const float* vertical = connectivity == 26 ? along_x.data() : s;
      for (std::size_t y = 0; y < ny; ++y) {
        float* o = &out[y * nx];
        const float* centre = &along_x[y * nx];
        const float* up = y > 0 ? vertical + (y - 1) * nx : centre;
        const float* down = y + 1 < ny ? vertical + (y + 1) * nx : centre;
        for (std::size_t x = 0; x < nx; ++x) o[x] = std::max(centre[x], std::max(up[x], down[x]));
      }
    };
    for (std::size_t z = range.begin(); z < range.end(); ++z) {
      plane_max(z, box);
      const float* s = r + z * plane;
      for (int dz : {-1, 1}) {
        if ((dz < 0 && z == 0) || (dz > 0 && z + 1 >= nz)) continue;
        const std::size_t zz = z + dz;
        if (connectivity == 26) {
          plane_max(zz, in_plane);
          for (std::size_t i = 0; i < plane; ++i) box[i] = std::max(box[i], in_plane[i]);
        } else {
          const float* t = r + zz * plane;
          for (std::size_t i = 0; i < plane; ++i) box[i] = std::max(box[i], t[i]);
        }
      }
      std::uint32_t* l = lab + z * plane;
      for (std::size_t i = 0; i < plane; ++i)
        if (s[i] < box[i]) l[i] = mark;
    }
  });
}

// Labels the regional maxima of `r` over the voxels where g > 0: connected plateaus of equal
// value with no higher neighbour. Numbered in raster order of their first voxel.
template <class Index>
std::uint32_t label_regional_maxima(const Array3<float>& r_arr, const Array3<float>& g_arr, int connectivity,
                                    const detail::Neighbourhood& nb, Array3<std::uint32_t>& labels) {
  constexpr std::uint32_t kNotMax = std::numeric_limits<std::uint32_t>::max();
  constexpr std::uint32_t kPending = kNotMax - 1;
  mark_below_a_neighbour(r_arr, connectivity, labels, kNotMax);
  const float* r = r_arr.data();
  const float* g = g_arr.data();
  std::uint32_t* lab = labels.data();
  std::uint32_t count = 0;
  std::vector<Index> plateau;
  for (std::size_t i = 0; i < r_arr.size(); ++i) {
    if (lab[i] != 0 || !(g[i] > 0)) continue;
    if ((i & 0xffff) == 0) check_interrupt();
    // A voxel with no higher neighbour: flood its plateau. It is a maximum unless one of the
    // plateau's voxels has a higher neighbour (is marked).
    const float v = r[i];
    plateau.assign(1, static_cast<Index>(i));
    lab[i] = kPending;
    bool is_max = true;
    for (std::size_t k = 0; k < plateau.size(); ++k) {
      nb.visit(plateau[k], [&](std::size_t j) {
        if (r[j] != v || !(g[j] > 0)) return;
        if (lab[j] == 0) {
          lab[j] = kPending;
          plateau.push_back(static_cast<Index>(j));
        } else if (lab[j] == kNotMax) {
          is_max = false;
        }
      });
    }
    if (is_max && count == kPending - 1) throw std::length_error("more than 4.29e9 watershed markers");
    const std::uint32_t id = is_max ? ++count : kNotMax;
    for (Index p : plateau) lab[p] = id;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, labels.size(), 1 << 16), [&](const auto& range) {
    for (std::size_t i = range.begin(); i < range.end(); ++i)
      if (lab[i] == kNotMax) lab[i] = 0;
  });
  return count;
}

// The flood's priority of a voxel: the integer squared distance (exact for an EDT in voxels).
inline std::uint32_t level_of(float d) {
  return static_cast<std::uint32_t>(static_cast<double>(d) * static_cast<double>(d) + 0.5);
}

template <class Index>
void flood(const Array3<float>& d_arr, Array3<std::uint32_t>& labels, const detail::Neighbourhood& nb) {
  const float* d = d_arr.data();
  std::uint32_t* lab = labels.data();
  std::uint32_t top = 0;
  for (std::size_t i = 0; i < d_arr.size(); ++i)
    if (d[i] > 0) top = std::max(top, level_of(d[i]));
  // A hierarchical queue (one FIFO per level, Meyer 1991): levels are taken from the highest
  // distance down; a voxel reached from a lower level than its own joins the current level, so
  // the flood never goes back up.
  std::vector<std::vector<Index>> queue(static_cast<std::size_t>(top) + 1);
  // Pore voxels hold a sentinel while flooding, so that a neighbour is rejected by reading its
  // label alone (the flood's accesses are scattered: each array read is a likely cache miss).
  constexpr std::uint32_t kPore = std::numeric_limits<std::uint32_t>::max();
  std::int64_t solid = 0;
  for (std::size_t i = 0; i < d_arr.size(); ++i) {
    if (!(d[i] > 0)) {
      lab[i] = kPore;
      continue;
    }
    ++solid;
    if (lab[i] != 0) queue[level_of(d[i])].push_back(static_cast<Index>(i));
  }
  // Progress (and Ctrl-C) every 2^16 voxels; no final line, the tool prints its own summary.
  Progress progress("watershed", solid, "voxels");
  constexpr std::size_t kAhead = 12;
  const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(d_arr.nx()),
                       plane = static_cast<std::ptrdiff_t>(d_arr.nx() * d_arr.ny());
  const std::ptrdiff_t around[9] = {-plane - row, -plane, -plane + row, -row, 0, row, plane - row, plane, plane + row};
  std::size_t popped = 0;
  for (std::size_t level = queue.size(); level-- > 0;) {
    std::vector<Index>& fifo = queue[level];
    for (std::size_t n = 0; n < fifo.size(); ++n) {
      // The flood's accesses are scattered, so ask for the labels and distances around a voxel
      // a few pops ahead of its turn (a hint only: the visiting order, hence the result, is
      // unchanged). This halves the flood's time on a 256^3 volume.
      if (n + kAhead < fifo.size()) {
        const std::size_t q = fifo[n + kAhead];
        for (std::ptrdiff_t o : around)
          if (static_cast<std::ptrdiff_t>(q) + o >= 0 && q + o < d_arr.size()) {
            __builtin_prefetch(lab + q + o, 1);
            __builtin_prefetch(d + q + o, 0);
          }
      }
      const std::size_t p = fifo[n];
      if ((++popped & 0xffff) == 0) progress.advance(0x10000);
      const std::uint32_t grain = lab[p];
      nb.visit(p, [&](std::size_t j) {
        if (lab[j] != 0) return;
        lab[j] = grain;
        const std::size_t lj = std::min<std::size_t>(level_of(d[j]), level);
        queue[lj].push_back(static_cast<Index>(j));
      });
    }
    std::vector<Index>().swap(fifo);  // drained: give its memory back
  }
  for (std::size_t i = 0; i < d_arr.size(); ++i)
    if (lab[i] == kPore) lab[i] = 0;
}

bool fits_32bit(const Array3<float>& a) { return a.size() < (std::size_t(1) << 32); }

}  // namespace

Array3<std::uint32_t> h_maxima_markers(const Array3<float>& distance, double h, int connectivity,
                                       std::uint32_t* count) {
  const detail::Neighbourhood nb(connectivity, distance.nz(), distance.ny(), distance.nx());
  Array3<std::uint32_t> markers(distance.nz(), distance.ny(), distance.nx(), 0);
  std::uint32_t n = 0;
  {
    Array3<float> r(distance.nz(), distance.ny(), distance.nx());
    const float hf = static_cast<float>(std::max(0.0, h));
    for (std::size_t i = 0; i < r.size(); ++i)
      r.data()[i] = distance.data()[i] > 0 ? distance.data()[i] - hf : -std::numeric_limits<float>::infinity();
    if (hf > 0) {
      if (fits_32bit(distance))
        reconstruct_by_dilation<std::uint32_t>(r, distance, nb);
      else
        reconstruct_by_dilation<std::uint64_t>(r, distance, nb);
    }
    n = fits_32bit(distance) ? label_regional_maxima<std::uint32_t>(r, distance, connectivity, nb, markers)
                             : label_regional_maxima<std::uint64_t>(r, distance, connectivity, nb, markers);
  }
  if (count) *count = n;
  return markers;
}

void watershed_from_markers(const Array3<float>& distance, Array3<std::uint32_t>& labels, int connectivity) {
  const detail::Neighbourhood nb(connectivity, distance.nz(), distance.ny(), distance.nx());
  if (fits_32bit(distance))
    flood<std::uint32_t>(distance, labels, nb);
  else
    flood<std::uint64_t>(distance, labels, nb);
}

}  // namespace idem::image
