// Voxel neighbourhoods for the queue-based image algorithms (hole filling, reconstruction,
// watershed): the 6 face neighbours or the 26 face, edge and corner neighbours of a voxel in a
// [z][y][x] volume, without padding the volume. Padding would cost a copy of every array the
// algorithms touch; instead interior voxels (the vast majority) take a fast path with linear
// offsets and only voxels on the volume's faces check bounds per neighbour.
// Private to lib/image.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace idem::image::detail {

struct Offset {
  int dz, dy, dx;
  std::ptrdiff_t linear;  // index difference in the [z][y][x] layout
};

class Neighbourhood {
 public:
  // connectivity: 6 or 26.
  Neighbourhood(int connectivity, std::size_t nz, std::size_t ny, std::size_t nx)
      : nz_(nz), ny_(ny), nx_(nx), slice_(ny * nx) {
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int manhattan = (dz != 0) + (dy != 0) + (dx != 0);
          if (manhattan == 0 || (connectivity == 6 && manhattan > 1)) continue;
          const std::ptrdiff_t lin = (static_cast<std::ptrdiff_t>(dz) * static_cast<std::ptrdiff_t>(ny) + dy) *
                                         static_cast<std::ptrdiff_t>(nx) + dx;
          const Offset o{dz, dy, dx, lin};
          all_.push_back(o);
          (lin < 0 ? before_ : after_).push_back(o);
        }
  }

  // Neighbours earlier (before) and later (after) in raster order.
  const std::vector<Offset>& all() const { return all_; }
  const std::vector<Offset>& before() const { return before_; }
  const std::vector<Offset>& after() const { return after_; }

  std::array<std::size_t, 3> coords(std::size_t i) const {
    const std::size_t z = i / slice_, r = i - z * slice_, y = r / nx_;
    return {z, y, r - y * nx_};
  }

  // Calls f(j) for every neighbour j of voxel i = (z, y, x) among `set`.
  template <class F>
  void visit(const std::vector<Offset>& set, std::size_t z, std::size_t y, std::size_t x, std::size_t i,
             F&& f) const {
    if (z > 0 && z + 1 < nz_ && y > 0 && y + 1 < ny_ && x > 0 && x + 1 < nx_) {
      for (const Offset& o : set) f(static_cast<std::size_t>(static_cast<std::ptrdiff_t>(i) + o.linear));
      return;
    }
    for (const Offset& o : set) {
      if ((o.dz < 0 && z == 0) || (o.dz > 0 && z + 1 >= nz_) || (o.dy < 0 && y == 0) ||
          (o.dy > 0 && y + 1 >= ny_) || (o.dx < 0 && x == 0) || (o.dx > 0 && x + 1 >= nx_))
        continue;
      f(static_cast<std::size_t>(static_cast<std::ptrdiff_t>(i) + o.linear));
    }
  }
  template <class F>
  void visit(std::size_t i, F&& f) const {
    const auto c = coords(i);
    visit(all_, c[0], c[1], c[2], i, f);
  }

  bool on_border(std::size_t z, std::size_t y, std::size_t x) const {
    return z == 0 || y == 0 || x == 0 || z + 1 == nz_ || y + 1 == ny_ || x + 1 == nx_;
  }

 private:
  std::size_t nz_, ny_, nx_, slice_;
  std::vector<Offset> all_, before_, after_;
};

}  // namespace idem::image::detail
