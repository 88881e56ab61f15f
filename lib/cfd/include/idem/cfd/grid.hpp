// The fluid's grid: a uniform Cartesian box of cells with a staggered (MAC, Harlow & Welch 1965)
// arrangement. The pressure lives at cell centres; the velocity component along axis c lives on
// the faces normal to c. Every field, cell-centred or face-centred, is stored in the same padded
// layout (one ghost layer on each side of every axis, and one extra plane for the last face),
// so that one linear index and one set of strides address the pressure of cell (i, j, k) and the
// three velocity components on its low faces alike:
//
//   u_x(i, j, k)  lives at x = lo_x + i·h_x,  y, z at the centre of cell (j, k)   i in [0, n_x]
//   p(i, j, k)    lives at the centre of cell (i, j, k)                            i in [0, n_x)
//
// Index ranges run from −1 (ghost) to n_a + 1 along each axis a. Ghost values carry the
// boundary conditions (lib/cfd/src/boundaries.cpp); the interior is what the scheme updates.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace idem::cfd {

// How one face of the box behaves (scene.fluid.boundaries; docs/file-formats.md).
enum class BoundaryType {
  kWall,      // no slip: u = velocity (a moving lid, or an inflow through its normal part)
  kSlip,      // free slip: zero normal velocity, zero tangential stress
  kPeriodic,  // wraps to the opposite face (which must be periodic too)
  kOutlet,    // pressure outlet: p = hydrostatic (p' = 0), zero normal gradient of velocity
};

const char* boundary_type_name(BoundaryType type);  // its name in boundary_types() (options.hpp)

struct BoundaryCondition {
  BoundaryType type = BoundaryType::kWall;
  std::array<double, 3> velocity{0, 0, 0};  // m/s, walls only: the wall's velocity
};

// The six faces, indexed by face_index(axis, side): x-, x+, y-, y+, z-, z+.
using Boundaries = std::array<BoundaryCondition, 6>;
inline constexpr int face_index(int axis, int side) { return 2 * axis + side; }
// "x-", "x+", ..., "z+"
const char* face_name(int face);

struct Grid {
  std::array<int, 3> cells{1, 1, 1};        // n_x, n_y, n_z
  std::array<double, 3> lo{0, 0, 0};        // m, box minimum corner
  std::array<double, 3> hi{1, 1, 1};        // m, box maximum corner

  double spacing(int axis) const { return (hi[axis] - lo[axis]) / cells[axis]; }  // m
  std::array<double, 3> spacing() const { return {spacing(0), spacing(1), spacing(2)}; }
  double cell_volume() const { return spacing(0) * spacing(1) * spacing(2); }  // m³
  std::size_t cell_count() const {
    return static_cast<std::size_t>(cells[0]) * cells[1] * cells[2];
  }
  // Centre of cell (i, j, k), m.
  std::array<double, 3> cell_centre(int i, int j, int k) const {
    return {lo[0] + (i + 0.5) * spacing(0), lo[1] + (j + 0.5) * spacing(1),
            lo[2] + (k + 0.5) * spacing(2)};
  }
  // Centre of the face of component `axis` with index (i, j, k), m.
  std::array<double, 3> face_centre(int axis, int i, int j, int k) const {
    std::array<double, 3> x = cell_centre(i, j, k);
    x[axis] -= 0.5 * spacing(axis);
    return x;
  }
};

// A scalar on the padded grid layout described above.
class Field {
 public:
  Field() = default;
  explicit Field(const std::array<int, 3>& cells, double value = 0.0);
  // A z window of the field (a rank's slab, solver.hpp): the planes k_begin − 1 … k_end + 1 only,
  // addressed by the global (i, j, k); Field(cells) is the window 0 … n_z.
  Field(const std::array<int, 3>& cells, int k_begin, int k_end, double value = 0.0);

  // The first and one-past-the-last plane of the window's interior (ghost planes k_begin − 1 and
  // k_end, k_end + 1 are held too).
  int k_begin() const { return k_begin_; }
  int k_end() const { return k_end_; }
  // The whole padded plane k (i, j from −1 to n + 1), plane_size() values; k in the window.
  double* plane(int k) { return data_.data() + static_cast<std::ptrdiff_t>(k - k_begin_ + 1) * sz_; }
  const double* plane(int k) const { return data_.data() + static_cast<std::ptrdiff_t>(k - k_begin_ + 1) * sz_; }
  std::size_t plane_size() const { return static_cast<std::size_t>(sz_); }

  // Linear index of (i, j, k); i, j, k in [−1, n + 1].
  std::ptrdiff_t index(int i, int j, int k) const { return offset_ + i + j * sy_ + k * sz_; }
  // Distance in the linear index between neighbours along `axis`.
  std::ptrdiff_t stride(int axis) const { return axis == 0 ? 1 : (axis == 1 ? sy_ : sz_); }
  std::array<std::ptrdiff_t, 3> strides() const { return {1, sy_, sz_}; }

  double& operator()(int i, int j, int k) { return data_[index(i, j, k)]; }
  double operator()(int i, int j, int k) const { return data_[index(i, j, k)]; }
  double& operator[](std::ptrdiff_t m) { return data_[m]; }
  double operator[](std::ptrdiff_t m) const { return data_[m]; }
  double* data() { return data_.data(); }
  const double* data() const { return data_.data(); }
  std::size_t size() const { return data_.size(); }
  void fill(double value);
  void swap(Field& other) noexcept { data_.swap(other.data_); }

 private:
  std::ptrdiff_t sy_ = 0, sz_ = 0, offset_ = 0;
  int k_begin_ = 0, k_end_ = 0;
  std::vector<double> data_;
};

}  // namespace idem::cfd
