#include "idem/cfd/grid.hpp"

#include "idem/cfd/options.hpp"

#include <algorithm>

namespace idem::cfd {

const char* boundary_type_name(BoundaryType type) { return boundary_types().name(type).c_str(); }

const char* face_name(int face) {
  static const char* kNames[6] = {"x-", "x+", "y-", "y+", "z-", "z+"};
  return kNames[face];
}

Field::Field(const std::array<int, 3>& cells, double value) : Field(cells, 0, cells[2], value) {}

Field::Field(const std::array<int, 3>& cells, int k_begin, int k_end, double value)
    : k_begin_(k_begin), k_end_(k_end) {
  // Indices −1 … n+1 along x and y, k_begin − 1 … k_end + 1 along z: n + 3 planes for the whole.
  const std::ptrdiff_t px = cells[0] + 3, py = cells[1] + 3, pz = k_end - k_begin + 3;
  sy_ = px;
  sz_ = px * py;
  offset_ = 1 + sy_ + (1 - static_cast<std::ptrdiff_t>(k_begin)) * sz_;
  data_.assign(static_cast<std::size_t>(px * py * pz), value);
}

void Field::fill(double value) { std::fill(data_.begin(), data_.end(), value); }

}  // namespace idem::cfd
