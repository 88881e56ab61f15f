// The checkpoint share of solver.hpp: the velocity components and the pressure in the serial
// padded layout, ghost layers included (the restored state is the saved one bit for bit, and a
// restored solver continues to the same bits), the time and the step count. On the slabs rank
// 0 gathers the whole fields and writes the serial solver's datasets, and every rank reads back
// the planes of its own window, so a checkpoint restarts on any number of ranks.
#include "idem/cfd/solver.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <vector>

#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"
#include "idem/io/h5.hpp"
#include "slab_comm.hpp"

namespace idem::cfd {

void FluidSolver::save_state(const h5::Group* gp) const {
  static const char* names[] = {"u", "v", "w"};
  std::array<std::vector<double>, 4> whole;
  for (int c = 0; c < 3; ++c) whole[c] = slabs_->gather_field(u_[c]);
  whole[3] = slabs_->gather_field(p_);
  if (rank_ != 0) return;
  if (!gp) throw std::logic_error("cfd::FluidSolver::save_state: no group on rank 0");
  const h5::Group& g = *gp;
  for (int c = 0; c < 3; ++c) g.write(names[c], whole[c].data(), {whole[c].size()});
  g.write("p", whole[3].data(), {whole[3].size()});
  g.set_attr("time", time_);
  g.set_attr("steps", steps_);
  g.set_attr("cells", std::vector<double>{double(n_[0]), double(n_[1]), double(n_[2])});
}

void FluidSolver::restore_state(const h5::Group& g) {
  const std::vector<double> cells{double(n_[0]), double(n_[1]), double(n_[2])};
  if (g.attr_doubles("cells") != cells)
    throw SchemaError(cat(g.where(), ": a fluid of other cells than this run's"));
  static const char* names[] = {"u", "v", "w"};
  auto load = [&](const char* name, Field& f) {
    const std::vector<double> v = g.read<double>(name);
    // The serial layout's planes −1 … n_z + 1; this rank keeps its window's.
    const std::size_t plane = f.plane_size(), whole = plane * (n_[2] + 3);
    if (v.size() != whole) throw SchemaError(cat(g.where(name), ": ", v.size(), " values, the field has ", whole));
    std::copy_n(v.begin() + static_cast<std::ptrdiff_t>(plane * kb_), f.size(), f.data());
  };
  for (int c = 0; c < 3; ++c) load(names[c], u_[c]);
  load("p", p_);
  time_ = g.attr_double("time");
  steps_ = static_cast<long>(g.attr_double("steps"));
  umax_valid_ = false;
}

}  // namespace idem::cfd
