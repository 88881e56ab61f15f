#include "idem/levelset/size_distribution.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <sstream>

#include "idem/core/strings.hpp"
#include "idem/io/atomic_output.hpp"
#include "idem/io/plot.hpp"

namespace idem::levelset {

namespace {

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// `digits` significant digits: 10 for the CSV, 3 for titles.
std::string num(double v, int digits = 10) {
  std::ostringstream o;
  o.precision(digits);
  o << v;
  return o.str();
}

}  // namespace

SizeSummary summarise(const SizeDistribution& s) {
  SizeSummary out;
  const size_t n = s.id.size();
  if (n == 0) return out;
  out.d_min = *std::min_element(s.diameter.begin(), s.diameter.end());
  out.d_max = *std::max_element(s.diameter.begin(), s.diameter.end());
  std::vector<std::pair<double, double>> built;  // d, volume
  for (size_t i = 0; i < n; ++i) {
    if (!s.reason[i].empty()) {
      ++out.skipped;
      continue;
    }
    ++out.built;
    built.emplace_back(s.diameter[i], static_cast<double>(s.voxel_count[i]));
  }
  if (built.empty()) return out;
  std::sort(built.begin(), built.end());
  double total = 0;
  for (const auto& b : built) total += b.second;
  // Percent finer at each grain's diameter, interpolated linearly in log d between grains.
  auto percentile = [&](double fraction) {
    double below = 0, prev_d = built.front().first, prev_f = 0;
    for (const auto& [d, vol] : built) {
      const double f = (below + vol) / total;
      if (f >= fraction) {
        if (f == prev_f || d == prev_d) return d;
        const double t = (fraction - prev_f) / (f - prev_f);
        return std::exp(std::log(prev_d) + t * (std::log(d) - std::log(prev_d)));
      }
      below += vol;
      prev_d = d;
      prev_f = f;
    }
    return built.back().first;
  };
  out.d10 = percentile(0.1);
  out.d50 = percentile(0.5);
  out.d90 = percentile(0.9);
  return out;
}

std::string sizes_path(const std::string& grains_path, const std::string& extension) {
  std::filesystem::path p(grains_path);
  return (p.parent_path() / (p.stem().string() + "_sizes" + extension)).string();
}

void write_size_csv(const std::string& path, const SizeDistribution& s) {
  std::ostringstream o;
  o << "id,voxel_count,equivalent_diameter,diameter_voxels,touches_edge,status,reason\n";
  for (size_t i = 0; i < s.id.size(); ++i)
    o << s.id[i] << "," << s.voxel_count[i] << "," << num(s.diameter[i]) << ","
      << num(s.voxel_size > 0 ? s.diameter[i] / s.voxel_size : 0) << "," << int(s.touches_edge[i]) << ","
      << (s.reason[i].empty() ? "built" : "skipped") << "," << csv_field(s.reason[i]) << "\n";
  io::write_text_file(path, o.str());
}

void write_size_plot(const std::string& path, const SizeDistribution& s, const SizeSummary& sum) {
  namespace plot = io::plot;
  if (s.id.empty()) return;
  // Size classes a factor √2 apart, in µm on a log axis.
  const double um = 1e-6;
  const double lo = std::floor(2 * std::log2(sum.d_min / um)) / 2, hi = std::ceil(2 * std::log2(sum.d_max / um)) / 2 + 0.5;
  const int classes = std::max(1, static_cast<int>(std::lround((hi - lo) * 2)));
  std::vector<double> built(classes, 0), skipped(classes, 0), volume(classes, 0);
  double total_built = 0;
  for (size_t i = 0; i < s.id.size(); ++i) {
    const int c = std::clamp(static_cast<int>(std::floor((std::log2(s.diameter[i] / um) - lo) * 2)), 0, classes - 1);
    (s.reason[i].empty() ? built : skipped)[c] += 1;
    if (s.reason[i].empty()) {
      volume[c] += static_cast<double>(s.voxel_count[i]);
      total_built += static_cast<double>(s.voxel_count[i]);
    }
  }
  auto edge = [&](int c) { return (lo + 0.5 * c) * std::log10(2.0); };  // log10 of µm
  // Step outlines of the two histograms.
  auto steps = [&](const std::vector<double>& count, std::vector<double>& x, std::vector<double>& y) {
    x.clear();
    y.clear();
    for (int c = 0; c < classes; ++c) {
      x.push_back(edge(c));
      y.push_back(count[c]);
      x.push_back(edge(c + 1));
      y.push_back(count[c]);
    }
    x.insert(x.begin(), edge(0));
    y.insert(y.begin(), 0);
    x.push_back(edge(classes));
    y.push_back(0);
  };
  plot::Figure fig(path, 1500, 700);
  plot::Panel left;
  left.left = 0.08;
  left.right = 0.47;
  left.bottom = 0.14;
  left.top = 0.86;
  left.x = {edge(0), edge(classes)};
  const double ymax = std::max(*std::max_element(built.begin(), built.end()), *std::max_element(skipped.begin(), skipped.end()));
  left.y = {0, std::max(1.0, 1.08 * ymax)};
  left.xlog = true;
  left.xlabel = "equivalent diameter (#gmm)";
  left.ylabel = "labels per size class (a factor 1.41 apart)";
  left.title = cat(s.id.size(), " labels: ", sum.built, " built, ", sum.skipped, " skipped");
  fig.panel(left);
  std::vector<double> x, y;
  steps(built, x, y);
  fig.line(x, y, plot::series_color(0), 2.0);
  steps(skipped, x, y);
  fig.line(x, y, plot::series_color(1), 2.0, 2);
  fig.legend({{"built", plot::series_color(0), true, 1, ""}, {"skipped (size rules, border, failed)", plot::series_color(1), true, 2, ""}},
             "tr");
  plot::Panel right = left;
  right.left = 0.57;
  right.right = 0.97;
  right.y = {0, 100};
  right.ylabel = "percent finer by volume (built grains)";
  right.title = cat("grading curve: d10 ", num(sum.d10 / um, 3), ", d50 ", num(sum.d50 / um, 3), ", d90 ",
                    num(sum.d90 / um, 3), " #gmm");
  right.title_scale = 0.9;
  fig.panel(right);
  std::vector<double> cx{edge(0)}, cy{0};
  double acc = 0;
  for (int c = 0; c < classes; ++c) {
    acc += volume[c];
    cx.push_back(edge(c + 1));
    cy.push_back(total_built > 0 ? 100 * acc / total_built : 0);
  }
  fig.line(cx, cy, plot::series_color(0), 2.0);
  fig.markers(cx, cy, plot::series_color(0), "circle", 5);
  fig.finish();
}

}  // namespace idem::levelset
