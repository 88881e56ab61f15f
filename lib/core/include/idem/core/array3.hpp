// A dense 3D array stored [z][y][x] with x fastest, the layout of CT stacks and of the HDF5
// datasets of docs/file-formats.md.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace idem {

template <class T>
class Array3 {
 public:
  Array3() = default;
  Array3(std::size_t nz, std::size_t ny, std::size_t nx, T value = T())
      : nz_(nz), ny_(ny), nx_(nx), data_(nz * ny * nx, value) {}

  std::size_t nz() const { return nz_; }
  std::size_t ny() const { return ny_; }
  std::size_t nx() const { return nx_; }
  std::size_t size() const { return data_.size(); }
  bool empty() const { return data_.empty(); }
  // {nz, ny, nx}
  std::array<std::size_t, 3> shape() const { return {nz_, ny_, nx_}; }

  std::size_t index(std::size_t z, std::size_t y, std::size_t x) const {
    return (z * ny_ + y) * nx_ + x;
  }
  T& operator()(std::size_t z, std::size_t y, std::size_t x) { return data_[index(z, y, x)]; }
  const T& operator()(std::size_t z, std::size_t y, std::size_t x) const {
    return data_[index(z, y, x)];
  }
  T* data() { return data_.data(); }
  const T* data() const { return data_.data(); }
  T* slice(std::size_t z) { return data_.data() + z * ny_ * nx_; }
  const T* slice(std::size_t z) const { return data_.data() + z * ny_ * nx_; }
  std::vector<T>& storage() { return data_; }
  const std::vector<T>& storage() const { return data_; }

 private:
  std::size_t nz_ = 0, ny_ = 0, nx_ = 0;
  std::vector<T> data_;
};

}  // namespace idem
