// H5MD run file with fluid snapshots, and its XDMF companion (output.hpp).
#include "idem/cfd/output.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <sstream>

#include "idem/cfd/solver.hpp"
#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"
#include "idem/core/version.hpp"
#include "idem/io/atomic_output.hpp"

namespace idem::cfd {

namespace fs = std::filesystem;

namespace {

std::vector<double> origin_of(const Grid& g) {
  const auto c = g.cell_centre(0, 0, 0);
  return {c[0], c[1], c[2]};
}
std::vector<double> spacing_of(const Grid& g) { return {g.spacing(0), g.spacing(1), g.spacing(2)}; }

void int_array_attr(hid_t obj, const char* name, const std::vector<int>& v) {
  hsize_t n = v.size();
  h5::Id space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  h5::Id a(H5Acreate2(obj, name, H5T_NATIVE_INT, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.valid() || H5Awrite(a.get(), H5T_NATIVE_INT, v.data()) < 0)
    throw IoError(cat("cannot write attribute '", name, "'"));
}

void string_array_attr(hid_t obj, const char* name, const std::vector<std::string>& v) {
  size_t width = 1;
  for (const auto& s : v) width = std::max(width, s.size() + 1);
  std::string packed(width * v.size(), '\0');
  for (size_t i = 0; i < v.size(); ++i) std::copy(v[i].begin(), v[i].end(), packed.begin() + i * width);
  h5::Id type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), width);
  H5Tset_strpad(type.get(), H5T_STR_NULLTERM);
  hsize_t n = v.size();
  h5::Id space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  h5::Id a(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.valid() || H5Awrite(a.get(), type.get(), packed.data()) < 0)
    throw IoError(cat("cannot write attribute '", name, "'"));
}

}  // namespace

// An H5MD time series (a group with step, time and value), growing one frame at a time.
class FluidRunWriter::Series {
 public:
  Series(const h5::Group& parent, const std::string& name, const std::vector<hsize_t>& frame_shape,
         const std::string& unit, int compression)
      : group_(parent.require_group(name)), frame_shape_(frame_shape) {
    frame_size_ = 1;
    for (auto d : frame_shape_) frame_size_ *= d;
    step_ = create(group_, "step", H5T_NATIVE_INT64, {}, 0);
    time_ = create(group_, "time", H5T_NATIVE_DOUBLE, {}, 0);
    value_ = create(group_, "value", H5T_NATIVE_DOUBLE, frame_shape_, compression);
    group_.set_attr("unit", "s", "time");
    if (!unit.empty()) group_.set_attr("unit", unit, "value");
  }

  const h5::Group& group() const { return group_; }
  const std::vector<hsize_t>& frame_shape() const { return frame_shape_; }
  hsize_t frame_size() const { return frame_size_; }
  long frames() const { return frames_; }

  // Frame f back from the file (for a checkpoint).
  void read_frame(long f, double* value) const {
    std::vector<hsize_t> start{static_cast<hsize_t>(f)}, count{1};
    for (auto d : frame_shape_) {
      start.push_back(0);
      count.push_back(d);
    }
    h5::Id fspace(H5Dget_space(value_.get()), H5Sclose);
    H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
    h5::Id mspace(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose);
    if (H5Dread(value_.get(), H5T_NATIVE_DOUBLE, mspace.get(), fspace.get(), H5P_DEFAULT, value) < 0)
      throw IoError(cat("cannot read frame ", f, " back from ", group_.where()));
  }

  void append(long step, double time, const double* value) {
    const std::int64_t s = step;
    extend_and_write(step_, {}, H5T_NATIVE_INT64, &s);
    extend_and_write(time_, {}, H5T_NATIVE_DOUBLE, &time);
    extend_and_write(value_, frame_shape_, H5T_NATIVE_DOUBLE, value);
    ++frames_;
  }

 private:
  h5::Id create(const h5::Group& g, const std::string& name, hid_t type, const std::vector<hsize_t>& shape,
                int compression) {
    std::vector<hsize_t> dims{0}, maxdims{H5S_UNLIMITED}, chunk{1};
    dims.insert(dims.end(), shape.begin(), shape.end());
    maxdims.insert(maxdims.end(), shape.begin(), shape.end());
    chunk.insert(chunk.end(), shape.begin(), shape.end());
    for (auto& c : chunk) c = std::max<hsize_t>(c, 1);
    if (shape.empty()) chunk[0] = 256;
    // Chunks of at most about 4 MiB: split the slowest spatial axis.
    auto bytes = [&] {
      hsize_t n = 8;
      for (auto c : chunk) n *= c;
      return n;
    };
    while (chunk.size() > 1 && bytes() > (4u << 20) && chunk[1] > 1) chunk[1] = (chunk[1] + 1) / 2;
    h5::Id space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxdims.data()), H5Sclose);
    h5::Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    H5Pset_obj_track_times(dcpl.get(), false);
    H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
    if (compression > 0) {
      H5Pset_shuffle(dcpl.get());
      H5Pset_deflate(dcpl.get(), static_cast<unsigned>(compression));
    }
    hid_t ds = H5Dcreate2(g.id(), name.c_str(), type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT);
    if (ds < 0) throw IoError(cat("cannot create dataset ", g.where(name)));
    return h5::Id(ds, H5Dclose);
  }

  void extend_and_write(const h5::Id& ds, const std::vector<hsize_t>& shape, hid_t type, const void* data) {
    std::vector<hsize_t> dims{static_cast<hsize_t>(frames_ + 1)}, start{static_cast<hsize_t>(frames_)}, count{1};
    for (auto d : shape) {
      dims.push_back(d);
      start.push_back(0);
      count.push_back(d);
    }
    if (H5Dset_extent(ds.get(), dims.data()) < 0) throw IoError(cat("cannot extend a dataset in ", group_.where()));
    h5::Id fspace(H5Dget_space(ds.get()), H5Sclose);
    H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
    h5::Id mspace(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose);
    if (H5Dwrite(ds.get(), type, mspace.get(), fspace.get(), H5P_DEFAULT, data) < 0)
      throw IoError(cat("cannot write a frame in ", group_.where(), " (disk full?)"));
  }

  h5::Group group_;
  std::vector<hsize_t> frame_shape_;
  hsize_t frame_size_ = 1;
  h5::Id step_, time_, value_;
  long frames_ = 0;
};

FluidRunWriter::FluidRunWriter(const std::string& path, const h5::FileInfo& info, const Grid& grid,
                               const Boundaries& boundaries)
    : path_(path), grid_(grid), boundaries_(boundaries),
      owned_(std::make_unique<h5::File>(h5::File::create(path))), file_(owned_.get()) {
  file_->write_info(info);
  h5::Group& root = file_->root();
  // H5MD 1.1 header.
  h5::Group h5md = root.require_group("h5md");
  int_array_attr(h5md.id(), "version", {1, 1});
  h5::Group author = h5md.require_group("author");
  author.set_attr("name", "idem");
  h5::Group creator = h5md.require_group("creator");
  creator.set_attr("name", "idem simulate");
  creator.set_attr("version", kVersion);
  create_series();
}

FluidRunWriter::FluidRunWriter(h5::File& file, const std::string& path, const Grid& grid)
    : path_(path), grid_(grid), file_(&file) {
  create_series();
}

void FluidRunWriter::create_series() {
  h5::Group& root = file_->root();
  const Grid& grid = grid_;
  const hsize_t nz = grid.cells[2], ny = grid.cells[1], nx = grid.cells[0];
  h5::Group fluid = root.require_group("fields/fluid");
  velocity_ = std::make_unique<Series>(fluid, "velocity", std::vector<hsize_t>{nz, ny, nx, 3}, "m/s", 1);
  pressure_ = std::make_unique<Series>(fluid, "pressure", std::vector<hsize_t>{nz, ny, nx}, "Pa", 1);
  void_fraction_ = std::make_unique<Series>(fluid, "void_fraction", std::vector<hsize_t>{nz, ny, nx}, "", 1);
  for (Series* s : {velocity_.get(), pressure_.get(), void_fraction_.get()}) {
    s->group().set_attr("origin", origin_of(grid));
    s->group().set_attr("spacing", spacing_of(grid));
    s->group().set_attr("origin", origin_of(grid), "value");
    s->group().set_attr("spacing", spacing_of(grid), "value");
  }
  void_fraction_->group().set_attr("description", "fluid volume fraction of each cell (1: no grain)");
  h5::Group obs = root.require_group("observables/fluid");
  kinetic_energy_ = std::make_unique<Series>(obs, "kinetic_energy", std::vector<hsize_t>{}, "J", 0);
  max_divergence_ = std::make_unique<Series>(obs, "max_divergence", std::vector<hsize_t>{}, "1/s", 0);
  max_velocity_ = std::make_unique<Series>(obs, "max_velocity", std::vector<hsize_t>{}, "m/s", 0);
}

FluidRunWriter::~FluidRunWriter() = default;

void FluidRunWriter::write_frame(const FluidSolver& solver, const std::vector<double>* solid_fraction) {
  const long step = solver.step_count();
  const double time = solver.time();
  solver.cell_velocities(buffer_);
  velocity_->append(step, time, buffer_.data());
  solver.cell_pressures(buffer_);
  pressure_->append(step, time, buffer_.data());
  buffer_.assign(grid_.cell_count(), 1.0);
  if (solid_fraction) {
    if (solid_fraction->size() != buffer_.size())
      throw IoError(cat("fluid frame: ", solid_fraction->size(), " solid fractions for ", buffer_.size(), " cells"));
    for (std::size_t c = 0; c < buffer_.size(); ++c) buffer_[c] = 1.0 - (*solid_fraction)[c];
  }
  void_fraction_->append(step, time, buffer_.data());
  const double ke = solver.kinetic_energy(), div = solver.max_divergence(), umax = solver.max_velocity();
  kinetic_energy_->append(step, time, &ke);
  max_divergence_->append(step, time, &div);
  max_velocity_->append(step, time, &umax);
  steps_.push_back(step);
  times_.push_back(time);
}

void FluidRunWriter::take_part(const FluidSolver& solver) {
  std::vector<double> scratch;
  solver.cell_velocities(scratch);
  solver.cell_pressures(scratch);
  solver.kinetic_energy();
  solver.max_divergence();
  solver.max_velocity();
}

void FluidRunWriter::save_frames(const h5::Group& g) const {
  g.write("step", std::vector<std::int64_t>(steps_.begin(), steps_.end()));
  g.write("time", times_);
  std::vector<double> frame;
  const std::pair<const char*, const Series*> fields[] = {
      {"velocity", velocity_.get()}, {"pressure", pressure_.get()}, {"void_fraction", void_fraction_.get()}};
  for (const auto& [name, series] : fields) {
    h5::Group sg = g.require_group(name);
    std::vector<hsize_t> shape = series->frame_shape();
    frame.resize(series->frame_size());
    for (long f = 0; f < series->frames(); ++f) {
      series->read_frame(f, frame.data());
      h5::DatasetOptions packed;
      packed.compression = 1;
      sg.write(cat(f), frame.data(), shape, packed);
    }
  }
  const std::pair<const char*, const Series*> scalars[] = {{"kinetic_energy", kinetic_energy_.get()},
                                                           {"max_divergence", max_divergence_.get()},
                                                           {"max_velocity", max_velocity_.get()}};
  for (const auto& [name, series] : scalars) {
    std::vector<double> v(series->frames());
    for (long f = 0; f < series->frames(); ++f) series->read_frame(f, &v[f]);
    g.write(name, v);
  }
}

void FluidRunWriter::restore_frames(const h5::Group& g) {
  if (!times_.empty()) throw std::logic_error("FluidRunWriter::restore_frames: frames were written already");
  const std::vector<std::int64_t> steps = g.read<std::int64_t>("step");
  const std::vector<double> times = g.read<double>("time");
  const std::vector<double> ke = g.read<double>("kinetic_energy"), div = g.read<double>("max_divergence"),
                            umax = g.read<double>("max_velocity");
  if (times.size() != steps.size() || ke.size() != steps.size() || div.size() != steps.size() ||
      umax.size() != steps.size())
    throw SchemaError(cat(g.where(), ": fluid frames of inconsistent counts"));
  const std::pair<const char*, Series*> fields[] = {
      {"velocity", velocity_.get()}, {"pressure", pressure_.get()}, {"void_fraction", void_fraction_.get()}};
  for (std::size_t f = 0; f < steps.size(); ++f) {
    for (const auto& [name, series] : fields) {
      const std::vector<double> v = g.group(name).read<double>(cat(f));
      if (v.size() != series->frame_size())
        throw SchemaError(cat(g.where(name), "/", f, ": ", v.size(), " values for a frame of ", series->frame_size()));
      series->append(static_cast<long>(steps[f]), times[f], v.data());
    }
    kinetic_energy_->append(static_cast<long>(steps[f]), times[f], &ke[f]);
    max_divergence_->append(static_cast<long>(steps[f]), times[f], &div[f]);
    max_velocity_->append(static_cast<long>(steps[f]), times[f], &umax[f]);
    steps_.push_back(static_cast<long>(steps[f]));
    times_.push_back(times[f]);
  }
}

void FluidRunWriter::commit() {
  if (!owned_) throw IoError("FluidRunWriter::commit: this writer adds fields to another's file (use finish)");
  h5::Group& root = file_->root();
  const hsize_t frames = times_.size();
  std::vector<std::int64_t> steps(steps_.begin(), steps_.end());
  // The grain groups of the run contract, for a run with no grains.
  h5::Group grains = root.require_group("particles/grains");
  h5::Group box = grains.require_group("box");
  int_array_attr(box.id(), "dimension", {3});
  std::vector<std::string> boundary;
  for (int a = 0; a < 3; ++a)
    boundary.push_back(boundaries_[face_index(a, 0)].type == BoundaryType::kPeriodic ? "periodic" : "none");
  string_array_attr(box.id(), "boundary", boundary);
  box.write("edges", std::vector<double>{grid_.hi[0] - grid_.lo[0], grid_.hi[1] - grid_.lo[1], grid_.hi[2] - grid_.lo[2]},
            {"m"});
  const std::pair<const char*, hsize_t> kGrainFields[] = {
      {"position", 3}, {"orientation", 4}, {"velocity", 3}, {"angular_velocity", 3}};
  const char* kGrainUnits[] = {"m", "", "m/s", "rad/s"};
  int u = 0;
  for (const auto& [name, width] : kGrainFields) {
    h5::Group g = grains.require_group(name);
    g.write("step", steps);
    g.write("time", times_, {"s"});
    g.write<double>("value", nullptr, {frames, 0, width}, {kGrainUnits[u++]});
  }
  const std::vector<double> zero(frames, 0.0);  // kinetic energy summed over no grains
  for (const char* name : {"kinetic_energy_x", "kinetic_energy_z"}) {
    h5::Group g = root.require_group(std::string("observables/") + name);
    g.write("step", steps);
    g.write("time", times_, {"s"});
    g.write("value", zero, {"J"});
    g.set_attr("description", "translational kinetic energy of the grains along this axis; this run has no grains");
  }
  finish();
  file_->commit();
  write_xdmf();
}

void FluidRunWriter::finish() {
  velocity_.reset();
  pressure_.reset();
  void_fraction_.reset();
  kinetic_energy_.reset();
  max_divergence_.reset();
  max_velocity_.reset();
}

void FluidRunWriter::write_xdmf() const {
  io::write_text_file(xdmf_path(path_), fluid_xdmf(fs::path(path_).filename().string(), grid_, times_));
}

std::string FluidRunWriter::xdmf_path(const std::string& h5_path) {
  fs::path p(h5_path);
  p.replace_extension(".xdmf");
  return p.string();
}

std::string fluid_xdmf(const std::string& h5_name, const Grid& grid, const std::vector<double>& times) {
  const int nx = grid.cells[0], ny = grid.cells[1], nz = grid.cells[2];
  const auto o = grid.cell_centre(0, 0, 0);
  const size_t frames = times.size();
  std::ostringstream x;
  x.precision(17);
  x << "<?xml version=\"1.0\" ?>\n"
    << "<!-- idem fluid run: " << h5_name << ". Points are cell centres; fields per docs/file-formats.md. -->\n"
    << "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
    << "  <Domain>\n"
    << "    <Grid Name=\"fluid\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  auto slab = [&](size_t f, const std::string& field, bool vector) {
    const std::string dims = cat(nz, " ", ny, " ", nx, vector ? " 3" : "");
    const std::string full = cat(frames, " ", dims);
    const int rank = vector ? 5 : 4;
    std::string start = cat(f), stride = "1", count = "1";
    for (int r = 1; r < rank; ++r) {
      start += " 0";
      stride += " 1";
    }
    count += cat(" ", dims);
    return cat("          <DataItem ItemType=\"HyperSlab\" Dimensions=\"", dims, "\" Type=\"HyperSlab\" NumberType=\"Float\" Precision=\"8\">\n",
               "            <DataItem Dimensions=\"3 ", rank, "\" Format=\"XML\">", start, " ", stride, " ", count,
               "</DataItem>\n",
               "            <DataItem Format=\"HDF\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"", full, "\">",
               h5_name, ":/fields/fluid/", field, "/value</DataItem>\n", "          </DataItem>\n");
  };
  for (size_t f = 0; f < frames; ++f) {
    x << "      <Grid Name=\"frame_" << f << "\" GridType=\"Uniform\">\n"
      << "        <Time Value=\"" << times[f] << "\"/>\n"
      << "        <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"" << nz << " " << ny << " " << nx << "\"/>\n"
      << "        <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n"
      << "          <DataItem Format=\"XML\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"3\">"
      << o[2] << " " << o[1] << " " << o[0] << "</DataItem>\n"
      << "          <DataItem Format=\"XML\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"3\">"
      << grid.spacing(2) << " " << grid.spacing(1) << " " << grid.spacing(0) << "</DataItem>\n"
      << "        </Geometry>\n"
      << "        <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n"
      << slab(f, "velocity", true) << "        </Attribute>\n"
      << "        <Attribute Name=\"pressure\" AttributeType=\"Scalar\" Center=\"Node\">\n"
      << slab(f, "pressure", false) << "        </Attribute>\n"
      << "        <Attribute Name=\"void_fraction\" AttributeType=\"Scalar\" Center=\"Node\">\n"
      << slab(f, "void_fraction", false) << "        </Attribute>\n"
      << "      </Grid>\n";
  }
  x << "    </Grid>\n  </Domain>\n</Xdmf>\n";
  return x.str();
}

}  // namespace idem::cfd
