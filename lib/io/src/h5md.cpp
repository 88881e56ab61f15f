#include "idem/io/h5md.hpp"

#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"
#include "idem/core/version.hpp"

namespace idem::io {

H5mdWriter::H5mdWriter(const std::string& path, const h5::FileInfo& info, size_t particles)
    : file_(h5::File::create(path)), particles_(particles) {
  h5::FileInfo i = info;
  if (i.schema.empty()) i.schema = "h5md";
  if (i.schema_version.empty()) i.schema_version = "1.1";
  file_.write_info(i);
  auto& root = file_.root();
  h5::Group h5md = root.create_group("h5md");
  h5md.set_attr("version", std::vector<long>{1, 1});
  h5::Group author = h5md.create_group("author");
  author.set_attr("name", "idem");
  h5::Group creator = h5md.create_group("creator");
  creator.set_attr("name", "idem");
  creator.set_attr("version", std::string(kVersion));
  h5::Group grains = root.require_group("particles/grains");
  h5::Group box = grains.create_group("box");
  box.set_attr("dimension", 3L);
  box.set_attr("boundary", std::vector<std::string>{"none", "none", "none"});
  particle_series_["position"] = make_series(grains, "position", {particles, 3}, "m");
  particle_series_["orientation"] = make_series(grains, "orientation", {particles, 4}, "");
  particle_series_["velocity"] = make_series(grains, "velocity", {particles, 3}, "m/s");
  particle_series_["angular_velocity"] = make_series(grains, "angular_velocity", {particles, 3}, "rad/s");
}

H5mdWriter::Series H5mdWriter::make_series(const h5::Group& parent, const std::string& name,
                                           const std::vector<hsize_t>& inner, const std::string& unit) {
  h5::Group g = parent.create_group(name);
  Series s;
  s.step = g.create_appendable<std::int64_t>("step", {});
  s.time = g.create_appendable<double>("time", {}, {"s"});
  h5::DatasetOptions o;
  o.unit = unit;
  s.value = g.create_appendable<double>("value", inner, o, inner.empty() ? 256 : 8);
  return s;
}

void H5mdWriter::write_frame(std::int64_t step, double time, const ParticleFrame& f) {
  auto check = [&](size_t n, const char* what) {
    if (n != particles_)
      throw IoError(cat("internal: frame ", what, " has ", n, " rows for ", particles_, " grains"));
  };
  check(f.position.size(), "position");
  check(f.orientation.size(), "orientation");
  check(f.velocity.size(), "velocity");
  check(f.angular_velocity.size(), "angular_velocity");
  auto put = [&](const char* name, const double* data) {
    Series& s = particle_series_[name];
    s.step.append(&step);
    s.time.append(&time);
    s.value.append(data);
  };
  if (particles_ > 0) {
    put("position", f.position[0].data());
    put("orientation", f.orientation[0].data());
    put("velocity", f.velocity[0].data());
    put("angular_velocity", f.angular_velocity[0].data());
  }
  ++frames_;
}

void H5mdWriter::write_observable(const std::string& name, std::int64_t step, double time, double value,
                                  const std::string& unit, const std::string& description) {
  auto it = observables_.find(name);
  if (it == observables_.end()) {
    h5::Group obs = file_.root().require_group("observables");
    it = observables_.emplace(name, make_series(obs, name, {}, unit)).first;
    if (!description.empty()) obs.set_attr("description", description, name);
  }
  it->second.step.append(&step);
  it->second.time.append(&time);
  it->second.value.append(&value);
}

void H5mdWriter::commit() {
  particle_series_.clear();
  observables_.clear();
  file_.commit();
}

}  // namespace idem::io
