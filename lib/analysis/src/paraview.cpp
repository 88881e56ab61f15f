#include "idem/analysis/paraview.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>

#include "idem/core/strings.hpp"
#include "idem/io/atomic_output.hpp"

namespace idem::analysis {

namespace fs = std::filesystem;

namespace {

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string frame_group(size_t f) {
  char b[32];
  std::snprintf(b, sizeof b, "frames/%06zu", f);
  return b;
}

}  // namespace

std::string run_xdmf(const RunData& run, const std::string& data_file) {
  const size_t n = run.grains(), frames = run.frames();
  const std::string file = xml_escape(data_file);
  auto item = [&](const std::string& dataset, int width) {
    return cat("          <DataItem Format=\"HDF\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"", n,
               width > 0 ? cat(" ", width) : std::string(), "\">", file, ":/", dataset, "</DataItem>\n");
  };
  auto attribute = [&](const std::string& name, const std::string& dataset, bool vector) {
    return cat("        <Attribute Name=\"", name, "\" AttributeType=\"", vector ? "Vector" : "Scalar",
               "\" Center=\"Node\">\n", item(dataset, vector ? 3 : 0), "        </Attribute>\n");
  };
  std::ostringstream x;
  x.precision(17);
  x << "<?xml version=\"1.0\" ?>\n"
    << "<!-- idem run " << xml_escape(run.name) << " (" << xml_escape(run.path)
    << "): its grains as points, one grid per frame; data in " << file
    << " (analyze; lib/analysis/include/idem/analysis/paraview.hpp). -->\n"
    << "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
    << "  <Domain>\n"
    << "    <Grid Name=\"" << xml_escape(run.name) << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (size_t f = 0; f < frames; ++f) {
    const std::string g = frame_group(f);
    x << "      <Grid Name=\"frame_" << f << "\" GridType=\"Uniform\">\n"
      << "        <Time Value=\"" << run.frame_time[f] << "\"/>\n"
      // Vertex cell i is point i. The Xdmf3 readers make no cells without the connectivity; with
      // it, vtkXdmfReader caches a grid by its topology and geometry paths, which differ per frame.
      << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\">\n"
      << "          <DataItem Format=\"HDF\" NumberType=\"Int\" Precision=\"8\" Dimensions=\"" << n << "\">" << file
      << ":/connectivity</DataItem>\n"
      << "        </Topology>\n"
      << "        <Geometry GeometryType=\"XYZ\">\n"
      << item(g + "/position", 3) << "        </Geometry>\n"
      << attribute("velocity", g + "/velocity", true) << attribute("angular_velocity", g + "/angular_velocity", true)
      << attribute("speed", g + "/speed", false) << attribute("initial_height", "initial_height", false)
      << attribute("diameter", "grain_diameter", false) << "      </Grid>\n";
  }
  x << "    </Grid>\n  </Domain>\n</Xdmf>\n";
  return x.str();
}

fs::path write_paraview_series(const RunData& run, const fs::path& results, h5::FileInfo info) {
  const size_t n = run.grains(), frames = run.frames();
  const fs::path data = results / (run.name + ".paraview.h5");
  const fs::path xdmf = results / (run.name + ".xdmf");
  {
    info.schema = kParaviewSchema;
    info.schema_version = kParaviewSchemaVersion;
    h5::File file = h5::File::create(data.string());
    file.write_info(info);
    auto& root = file.root();
    root.set_attr("run", run.path);
    root.write("time", run.frame_time, {"s"});
    std::vector<double> z0(n);
    for (size_t i = 0; i < n; ++i) z0[i] = run.x(0, i)[2];
    root.write("initial_height", z0, {"m"});
    root.write("grain_diameter", run.grain_diameter, {"m"});
    std::vector<std::int64_t> connectivity(n);
    for (size_t i = 0; i < n; ++i) connectivity[i] = static_cast<std::int64_t>(i);
    root.write("connectivity", connectivity);
    std::vector<double> speed(n);
    for (size_t f = 0; f < frames; ++f) {
      const h5::Group g = root.require_group(frame_group(f));
      g.write("position", run.position[f * n].data(), {n, 3}, {"m"});
      g.write("velocity", run.velocity[f * n].data(), {n, 3}, {"m/s"});
      g.write("angular_velocity", run.angular_velocity[f * n].data(), {n, 3}, {"rad/s"});
      for (size_t i = 0; i < n; ++i) {
        const Vec3& v = run.v(f, i);
        speed[i] = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      }
      g.write("speed", speed, {"m/s"});
    }
    file.commit();
  }
  io::write_text_file(xdmf, run_xdmf(run, data.filename().string()));
  return xdmf;
}

}  // namespace idem::analysis
