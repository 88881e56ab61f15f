// Run files in H5MD 1.1 (de Buyl, Colberg & Höfling 2014, https://www.nongnu.org/h5md/):
//   /h5md                      version [1, 1], author, creator
//   /particles/grains/box      dimension 3, boundary none
//   /particles/grains/{position,orientation,velocity,angular_velocity}/{step,time,value}
//   /observables/NAME/{step,time,value}
// with the idem root attributes (schema "h5md", creator, config, inputs) on top, and a `unit`
// attribute on every value with a unit. Frames are appended as the run goes; the file lives
// under a temporary name until commit().
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "idem/io/h5.hpp"

namespace idem::io {

struct ParticleFrame {
  std::vector<std::array<double, 3>> position;          // m
  std::vector<std::array<double, 4>> orientation;       // quaternion w, x, y, z (body -> lab)
  std::vector<std::array<double, 3>> velocity;          // m/s
  std::vector<std::array<double, 3>> angular_velocity;  // rad/s (lab)
};

class H5mdWriter {
 public:
  // Creates `path` (atomically) for `particles` grains in group /particles/grains.
  H5mdWriter(const std::string& path, const h5::FileInfo& info, size_t particles);

  void write_frame(std::int64_t step, double time, const ParticleFrame& frame);
  // Appends one value of a scalar observable (created on first use with its unit).
  void write_observable(const std::string& name, std::int64_t step, double time, double value,
                        const std::string& unit, const std::string& description = "");

  h5::File& file() { return file_; }
  size_t frames() const { return frames_; }
  // Finishes the file and renames it to its final name.
  void commit();

 private:
  struct Series {
    h5::Appendable step, time, value;
  };
  Series make_series(const h5::Group& parent, const std::string& name, const std::vector<hsize_t>& inner,
                     const std::string& unit);
  h5::File file_;
  size_t particles_;
  size_t frames_ = 0;
  std::map<std::string, Series> particle_series_;
  std::map<std::string, Series> observables_;
};

}  // namespace idem::io
