#include "figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>

#include "idem/core/strings.hpp"
#include "plot.hpp"

namespace idem::analysis::figures {

namespace {

constexpr int kWidth = 1500, kHeight = 1050;
const char* const kDisc = "●";
const char* const kSquare = "■";

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

std::string sig(double v) {
  if (!std::isfinite(v)) return "n/a";
  char b[64];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

int condition_color(const std::string& c) { return c == "wet" ? 2 : 3; }  // blue wet, orange dry
const char* condition_symbol(const std::string& c) { return c == "wet" ? kSquare : kDisc; }
const char* condition_shape(const std::string& c) { return c == "wet" ? "square" : "circle"; }

// "M07" for a member of the series, else the run's name.
std::string short_name(const RunSummary& r) {
  return r.morphology > 0 ? cat("M", r.morphology < 10 ? "0" : "", r.morphology) : r.name;
}

size_t nearest_frame(const RunData& r, double t) {
  size_t best = 0;
  for (size_t f = 1; f < r.frames(); ++f)
    if (std::fabs(r.frame_time[f] - t) < std::fabs(r.frame_time[best] - t)) best = f;
  return best;
}

// Boxes for `n` panels side by side between `left` and `right`, with `gap` between them.
std::vector<std::pair<double, double>> columns(size_t n, double left, double right, double gap) {
  std::vector<std::pair<double, double>> out;
  const double w = (right - left - gap * (n - 1)) / n;
  for (size_t i = 0; i < n; ++i) out.push_back({left + i * (w + gap), left + i * (w + gap) + w});
  return out;
}

}  // namespace

void trajectories(const std::filesystem::path& png, const std::string& condition,
                  const std::vector<const RunData*>& runs, const std::vector<RunSummary>& summaries) {
  if (runs.empty()) return;
  // Shared axes, each run in its own mean diameters.
  std::vector<double> xs{0.0}, zs{0.0};
  for (const RunData* r : runs) {
    const double d = r->mean_diameter;
    for (const Vec3& p : r->position) {
      xs.push_back(p[0] / d);
      zs.push_back(p[2] / d);
    }
  }
  plot::Figure fig(png, kWidth, kHeight);
  fig.page_title(cat("Grain trajectories (", condition, "), coloured by initial height"));
  const auto boxes = columns(runs.size(), 0.08, 0.87, 0.07);
  for (size_t k = 0; k < runs.size(); ++k) {
    const RunData& r = *runs[k];
    const double d = r.mean_diameter;
    const RunSummary* s = nullptr;
    for (const auto& c : summaries)
      if (c.name == r.name) s = &c;
    plot::Panel p;
    p.left = boxes[k].first;
    p.right = boxes[k].second;
    p.bottom = 0.09;
    p.top = 0.86;
    p.x = plot::padded_range(xs, 0.03);
    p.y = plot::padded_range(zs, 0.03, true);
    p.xlabel = "x/d";
    p.ylabel = "z/d";
    p.title = cat(r.name, " (S = ", fixed(r.mean_sphericity, 3), "), t = 0 to ", sig(r.end_time()), " s");
    if (s)
      p.subtitle = cat("x#ddisp#u = ", fixed(s->x_disp, 2), ", z#ddisp#u = ", fixed(s->z_disp, 2),
                       ", runout = ", fixed(s->runout, 2), " (in d)");
    fig.panel(p);
    // Colour: initial height as a fraction of the column's height H.
    double h = 0;
    for (size_t i = 0; i < r.grains(); ++i) h = std::max(h, r.x(0, i)[2] + 0.5 * r.grain_diameter[i]);
    if (!(h > 0)) h = 1;
    std::vector<double> ex, ez;
    for (size_t i = 0; i < r.grains(); ++i) {
      std::vector<double> x(r.frames()), z(r.frames());
      for (size_t f = 0; f < r.frames(); ++f) {
        x[f] = r.x(f, i)[0] / d;
        z[f] = r.x(f, i)[2] / d;
      }
      fig.line_cmap1(x, z, r.x(0, i)[2] / h, 1.2);
      ex.push_back(x.back());
      ez.push_back(z.back());
    }
    fig.markers(ex, ez, plot::kBlack, "circle", 2.5);
    const double edge = initial_edge(r) / d;
    fig.line({edge, edge}, {p.y.lo, p.y.hi}, plot::kGrey, 1.5, 2);
    fig.vertical_text(edge + 0.012 * (p.x.hi - p.x.lo), p.y.lo + 0.5 * (p.y.hi - p.y.lo), "initial edge", 0.75);
  }
  fig.colorbar(0.895, 0.91, 0.09, 0.86, 0, 1, "initial height z#d0#u/H (H: column height)");
  fig.text_page(0.5, 0.015, "black dots: positions at the last frame; dashed: the column's initial front", 0.8);
  fig.finish();
}

void snapshots(const std::filesystem::path& png, const std::string& condition,
               const std::vector<const RunData*>& runs, const std::vector<double>& times) {
  if (runs.empty() || times.empty()) return;
  // Equal scales along x and z, the same for every panel: each panel is as wide as the grains
  // are spread at its time, each row as tall as its run's column.
  const size_t rows = runs.size(), cols = times.size();
  std::vector<std::vector<size_t>> frame(rows, std::vector<size_t>(cols));
  std::vector<std::vector<double>> width(rows, std::vector<double>(cols));
  std::vector<double> height(rows, 0.0);
  double vmax = 0;
  for (size_t k = 0; k < rows; ++k) {
    const RunData& r = *runs[k];
    const double d = r.mean_diameter;
    for (size_t c = 0; c < cols; ++c) {
      frame[k][c] = nearest_frame(r, times[c]);
      double xmax = 1;
      for (size_t i = 0; i < r.grains(); ++i) {
        const Vec3& x = r.x(frame[k][c], i);
        const Vec3& v = r.v(frame[k][c], i);
        const double rad = 0.5 * r.grain_diameter[i] / d;
        xmax = std::max(xmax, x[0] / d + rad);
        height[k] = std::max(height[k], x[2] / d + rad);
        vmax = std::max(vmax, std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
      }
      width[k][c] = 1.04 * xmax + 0.5;  // from the back wall, with a margin
    }
    height[k] = 1.03 * height[k] + 0.5;
  }
  if (!(vmax > 0)) vmax = 1e-3;
  // Pixels per d: the widest row fits the page width, the tallest column 850 pixels.
  const double left_px = 150, right_px = 190, gap_px = 40, top_px = 100, row_top_px = 40, row_bottom_px = 70;
  double widest = 0, tallest = 0;
  for (size_t k = 0; k < rows; ++k) {
    double w = 0;
    for (double x : width[k]) w += x;
    widest = std::max(widest, w);
    tallest = std::max(tallest, height[k]);
  }
  const double scale = std::min((kWidth - left_px - right_px - gap_px * (cols - 1)) / widest, 850.0 / tallest);
  double page_h = top_px + 20;
  for (size_t k = 0; k < rows; ++k) page_h += row_top_px + scale * height[k] + row_bottom_px;
  const int H = static_cast<int>(std::ceil(std::max(page_h, 500.0)));
  // As wide as the panels need (the colour bar beside them), within [1000, kWidth] pixels.
  const int W = static_cast<int>(
      std::clamp(std::ceil(left_px + right_px + gap_px * (cols - 1) + scale * widest), 1000.0, double(kWidth)));
  plot::Figure fig(png, W, H);
  fig.page_title(cat("Velocity snapshots (", condition, ")"));
  double y_px = top_px;  // from the top of the page
  double bar_top = 1, bar_bottom = 0;
  for (size_t k = 0; k < rows; ++k) {
    const RunData& r = *runs[k];
    const double d = r.mean_diameter;
    y_px += row_top_px;
    const double top = 1 - y_px / H, bottom = 1 - (y_px + scale * height[k]) / H;
    if (k == 0) bar_top = top;
    bar_bottom = bottom;
    double x_px = left_px;
    for (size_t c = 0; c < cols; ++c) {
      const size_t f = frame[k][c];
      plot::Panel p;
      p.left = x_px / W;
      p.right = (x_px + scale * width[k][c]) / W;
      x_px += scale * width[k][c] + gap_px;
      p.top = top;
      p.bottom = bottom;
      p.x = {-0.5, width[k][c] - 0.5};
      p.y = {0, height[k]};
      p.xtick = plot::nice_step(width[k][c], std::max(1.0, scale * width[k][c] / 55.0));
      p.ytick = plot::nice_step(height[k], std::max(1.0, scale * height[k] / 45.0));
      p.xlabel = "x/d";
      p.ylabel = c == 0 ? cat(r.name, "   z/d") : "";
      p.ynumbers = c == 0;
      p.title = cat("t = ", sig(r.frame_time[f]), " s");
      p.title_scale = 0.85;
      fig.panel(p);
      std::vector<double> x, z, rad, val;
      for (size_t i = 0; i < r.grains(); ++i) {
        const Vec3& v = r.v(f, i);
        x.push_back(r.x(f, i)[0] / d);
        z.push_back(r.x(f, i)[2] / d);
        rad.push_back(0.5 * r.grain_diameter[i] / d);
        val.push_back(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) / vmax);
      }
      fig.discs(x, z, rad, val);
    }
    y_px += scale * height[k] + row_bottom_px;
  }
  const double bar_left = (left_px + gap_px * (cols - 1) + scale * widest + 40) / W;
  fig.colorbar(bar_left, bar_left + 18.0 / W, bar_bottom, bar_top, 0, vmax, "speed (m/s)");
  fig.finish();
}

void energy(const std::filesystem::path& png, const std::string& condition, const std::vector<EnergyCurve>& curves) {
  if (curves.empty()) return;
  std::vector<double> ts, exs, ezs;
  for (const auto& c : curves) {
    ts.insert(ts.end(), c.series.t_star.begin(), c.series.t_star.end());
    exs.insert(exs.end(), c.series.ex_star.begin(), c.series.ex_star.end());
    ezs.insert(ezs.end(), c.series.ez_star.begin(), c.series.ez_star.end());
  }
  plot::Figure fig(png, kWidth, kHeight);
  fig.page_title(cat("Mean kinetic energy per grain (", condition, "), eq. 37"));
  std::vector<plot::LegendEntry> legend;
  for (size_t k = 0; k < curves.size(); ++k) legend.push_back({curves[k].label, plot::series_color(k), true, 1, ""});
  for (int panel = 0; panel < 2; ++panel) {
    plot::Panel p;
    p.left = 0.1;
    p.right = 0.96;
    p.top = panel == 0 ? 0.9 : 0.44;
    p.bottom = panel == 0 ? 0.56 : 0.09;
    p.x = plot::padded_range(ts, 0.0, true);
    p.y = plot::padded_range(panel == 0 ? exs : ezs, 0.08, true);
    p.y.hi += 0.06 * curves.size() * (p.y.hi - p.y.lo) / 2;  // room for the legend
    p.xlabel = "t/√(d/g)";
    p.ylabel = panel == 0 ? "E#dx#u/mgd" : "E#dz#u/mgd";
    p.title = panel == 0 ? "horizontal: E#dx#u = mean over grains of m v#dx#u²/2"
                         : "vertical: E#dz#u = mean over grains of m v#dz#u²/2";
    fig.panel(p);
    for (size_t k = 0; k < curves.size(); ++k)
      fig.line(curves[k].series.t_star, panel == 0 ? curves[k].series.ex_star : curves[k].series.ez_star,
               plot::series_color(k), 2.0);
    if (panel == 0) fig.legend(legend, "tl", 0.8);
  }
  fig.finish();
}

namespace {
// The groups of `runs` (RunSummary::group) in order of appearance, each with its condition and
// colour: the condition's colour when each condition has one group, else one colour per group.
struct Series {
  std::string group, condition;
  std::string label;  // the group without the key=value parts every group shares
  int color = 0;
};
std::vector<Series> series_of(const std::vector<RunSummary>& runs) {
  std::vector<Series> out;
  std::vector<std::string> conditions;
  for (const auto& r : runs) {
    const std::string g = r.group.empty() ? r.condition : r.group;
    if (std::none_of(out.begin(), out.end(), [&](const Series& s) { return s.group == g; })) out.push_back({g, r.condition, "", 0});
    if (std::find(conditions.begin(), conditions.end(), r.condition) == conditions.end()) conditions.push_back(r.condition);
  }
  for (size_t i = 0; i < out.size(); ++i)
    out[i].color = out.size() == conditions.size() ? condition_color(out[i].condition) : plot::series_color(i);
  std::vector<std::vector<std::string>> parts;
  for (const Series& g : out) {
    parts.emplace_back();
    for (std::string_view rest = g.group;;) {
      const size_t comma = rest.find(", ");
      parts.back().emplace_back(rest.substr(0, comma));
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 2);
    }
  }
  for (size_t i = 0; i < out.size(); ++i) {
    out[i].label = parts[i][0];
    for (size_t k = 1; k < parts[i].size(); ++k) {
      const bool shared = std::all_of(parts.begin(), parts.end(), [&](const std::vector<std::string>& p) {
        return std::find(p.begin(), p.end(), parts[i][k]) != p.end();
      });
      if (!shared) out[i].label += ", " + parts[i][k];
    }
  }
  return out;
}
bool in_group(const RunSummary& r, const Series& s) { return (r.group.empty() ? r.condition : r.group) == s.group; }

// One group's runs as markers against their sphericity (value(run) on y), named beside the
// points when `label_points`, with their legend entry; the panel `p` is the current one.
template <class Value>
void group_markers(plot::Figure& fig, const plot::Panel& p, const std::vector<RunSummary>& runs, const Series& g,
                   Value value, bool label_points, std::vector<plot::LegendEntry>& legend, bool entry = true) {
  std::vector<double> x, y;
  std::vector<std::string> names;
  for (const auto& r : runs)
    if (in_group(r, g) && std::isfinite(r.mean_sphericity)) {
      x.push_back(r.mean_sphericity);
      y.push_back(value(r));
      names.push_back(short_name(r));
    }
  fig.markers(x, y, g.color, condition_shape(g.condition));
  if (label_points)
    for (size_t i = 0; i < x.size(); ++i)
      fig.text(x[i] + 0.012 * (p.x.hi - p.x.lo), y[i] - 0.015 * (p.y.hi - p.y.lo), names[i], 0.0, 0.65);
  if (entry) legend.push_back({cat(g.label, " runs"), g.color, false, 1, condition_symbol(g.condition)});
}

// The paper's fits at t = 0.45 s (its fig. 11): x_disp = β e^{α S}.
struct PaperLaw {
  const char* condition;
  double alpha, beta;
};
constexpr PaperLaw kPaperLaws[] = {{"dry", 7.0649, 0.0117}, {"wet", 2.6209, 0.5968}};
}  // namespace

void displacement(const std::filesystem::path& png, const std::vector<RunSummary>& runs,
                  const std::map<std::string, ExponentialFit>& fits) {
  std::vector<double> ss, xs, zs;
  for (const auto& r : runs)
    if (std::isfinite(r.mean_sphericity)) {
      ss.push_back(r.mean_sphericity);
      xs.push_back(r.x_disp);
      zs.push_back(r.z_disp);
    }
  if (ss.empty()) return;
  const plot::Range sr = plot::padded_range(ss, 0.08);
  const std::vector<Series> series = series_of(runs);
  // Fit curves over the sphericities of their group.
  std::map<std::string, std::pair<std::vector<double>, std::vector<double>>> curve;
  for (const auto& g : series) {
    auto it = fits.find(g.group);
    if (it == fits.end() || !it->second.ok) continue;
    std::vector<double> cs;
    for (const auto& r : runs)
      if (in_group(r, g) && std::isfinite(r.mean_sphericity)) cs.push_back(r.mean_sphericity);
    const plot::Range cr = plot::padded_range(cs, 0.05);
    auto& [cx, cy] = curve[g.group];
    for (int k = 0; k <= 100; ++k) {
      const double s = cr.lo + (cr.hi - cr.lo) * k / 100.0;
      cx.push_back(s);
      cy.push_back(it->second.beta * std::exp(it->second.alpha * s));
      xs.push_back(cy.back());
    }
  }
  // The paper's law of each condition present, over the same sphericities, for comparison.
  std::vector<const PaperLaw*> laws;
  std::map<const PaperLaw*, std::pair<std::vector<double>, std::vector<double>>> law_curve;
  for (const PaperLaw& law : kPaperLaws) {
    if (std::none_of(series.begin(), series.end(), [&](const Series& g) { return g.condition == law.condition; }))
      continue;
    laws.push_back(&law);
    auto& [lx, ly] = law_curve[&law];
    for (int k = 0; k <= 100; ++k) {
      const double s = sr.lo + (sr.hi - sr.lo) * k / 100.0;
      lx.push_back(s);
      ly.push_back(law.beta * std::exp(law.alpha * s));
    }
  }
  const bool label_points = ss.size() <= 10;
  plot::Figure fig(png, kWidth, kHeight);
  fig.page_title("Mean grain displacement against sphericity (fig. 11)");
  for (int panel = 0; panel < 2; ++panel) {
    plot::Panel p;
    p.left = 0.1;
    p.right = 0.96;
    p.top = panel == 0 ? 0.9 : 0.44;
    p.bottom = panel == 0 ? 0.56 : 0.09;
    p.x = sr;
    p.y = plot::padded_range(panel == 0 ? xs : zs, 0.1, true);
    // Room above the data for the legend: about 9 % of the panel per entry. Beyond a dry and a
    // wet series (a grid's groups), a group's runs and its fit share one entry.
    const bool compact = series.size() > 2;
    // The lower panel of a grid's groups has no legend of its own: its colours are the upper one's.
    const double entries =
        panel == 1 && compact
            ? 0.0
            : static_cast<double>(series.size() * (panel == 0 && !compact ? 2 : 1) + (panel == 0 ? laws.size() : 0));
    p.y.hi += 0.1 * entries * (p.y.hi - p.y.lo);
    p.xlabel = "mean sphericity S (Krumbein)";
    p.ylabel = panel == 0 ? "x#ddisp#u = mean(x − x#d0#u)/d" : "z#ddisp#u = mean(z#d0#u − z)/d";
    p.title = panel == 0 ? "horizontal displacement and the fit x#ddisp#u = β e#uαS#d"
              : compact  ? "vertical displacement (drop); colours as above"
                         : "vertical displacement (drop)";
    fig.panel(p);
    std::vector<plot::LegendEntry> legend;
    for (const auto& g : series) {
      group_markers(fig, p, runs, g, [&](const RunSummary& r) { return panel == 0 ? r.x_disp : r.z_disp; },
                    label_points, legend, !compact);
      if (panel == 0) {
        const std::string symbol = compact ? condition_symbol(g.condition) : "";
        auto it = fits.find(g.group);
        if (it != fits.end() && it->second.ok) {
          const auto& f = it->second;
          fig.line(curve[g.group].first, curve[g.group].second, g.color, 2.0, 2);
          legend.push_back({cat(g.label, compact ? ": β = " : " fit: β = ", sig(f.beta), ", α = ", sig(f.alpha),
                                ", r² = ", fixed(f.r2, 3)),
                            g.color, true, 2, symbol});
        } else if (it != fits.end()) {
          legend.push_back({cat(g.label, ": no fit (", it->second.why, ")"), g.color, false, 1, symbol});
        }
      }
    }
    if (panel == 0)
      for (const PaperLaw* law : laws) {
        // Clipped to the panel: the dry law grows as e^{7 S}.
        std::vector<double> lx, ly;
        for (size_t k = 0; k < law_curve[law].first.size(); ++k)
          if (law_curve[law].second[k] <= p.y.hi) {
            lx.push_back(law_curve[law].first[k]);
            ly.push_back(law_curve[law].second[k]);
          }
        const int style = std::string(law->condition) == "wet" ? 3 : 4;
        fig.line(lx, ly, plot::kBlack, 1.5, style);
        legend.push_back({cat("the paper, ", law->condition, ": β = ", sig(law->beta), ", α = ", sig(law->alpha)),
                          plot::kBlack, true, style, ""});
      }
    if (!legend.empty()) fig.legend(legend, "tl", 0.8);
  }
  fig.finish();
}

void energy_max(const std::filesystem::path& png, const std::vector<RunSummary>& runs) {
  std::vector<double> ss, ex, ez;
  for (const auto& r : runs)
    if (std::isfinite(r.mean_sphericity)) {
      ss.push_back(r.mean_sphericity);
      ex.push_back(r.ex_max);
      ez.push_back(r.ez_max);
    }
  if (ss.empty()) return;
  const std::vector<Series> series = series_of(runs);
  plot::Figure fig(png, kWidth, kHeight);
  fig.page_title("Maximum of the mean kinetic energy against sphericity (fig. 12 II)");
  for (int panel = 0; panel < 2; ++panel) {
    plot::Panel p;
    p.left = 0.1;
    p.right = 0.96;
    p.top = panel == 0 ? 0.9 : 0.44;
    p.bottom = panel == 0 ? 0.56 : 0.09;
    p.x = plot::padded_range(ss, 0.08);
    p.y = plot::padded_range(panel == 0 ? ex : ez, 0.1, true);
    p.y.hi += 0.1 * series.size() * (p.y.hi - p.y.lo);  // room for the legend
    p.xlabel = "mean sphericity S (Krumbein)";
    p.ylabel = panel == 0 ? "E#u x#d#dmax#u/mgd" : "E#u z#d#dmax#u/mgd";
    p.title = panel == 0 ? "horizontal" : "vertical";
    fig.panel(p);
    std::vector<plot::LegendEntry> legend;
    for (const auto& g : series)
      group_markers(fig, p, runs, g, [&](const RunSummary& r) { return panel == 0 ? r.ex_max : r.ez_max; },
                    ss.size() <= 10, legend);
    fig.legend(legend, "tl", 0.8);
  }
  fig.finish();
}

}  // namespace idem::analysis::figures
