#include "idem/io/plot.hpp"

#include <plplot/plplot.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "idem/core/error.hpp"
#include "idem/core/log.hpp"
#include "idem/core/strings.hpp"

namespace idem::io::plot {

namespace {

// Character heights relative to PLplot's default, which is large on a 1500-pixel page.
constexpr double kText = 0.62;

void char_scale(double s) { plschr(0, kText * s); }

// PLplot ends the process on a fatal error (plexit); say so in the tool's words first. The
// figure being drawn stays under its temporary name, which never looks finished.
int on_plplot_exit(PLCHAR_VECTOR message) {
  log::error("plotting failed (PLplot): ", message ? message : "unknown error");
  return static_cast<int>(ExitCode::kInput);
}

bool has_pngcairo() {
  const char* menu_store[128];
  const char* dev_store[128];
  const char** menu = menu_store;
  const char** devs = dev_store;
  int n = 128;
  plgFileDevs(&menu, &devs, &n);
  for (PLINT i = 0; i < n; ++i)
    if (devs[i] && std::strcmp(devs[i], "pngcairo") == 0) return true;
  return false;
}

void set_palette() {
  // 0 background, 1 axes and text, 2-11 series (Tableau 10), 12 grey.
  static const int rgb[13][3] = {{255, 255, 255}, {0, 0, 0},       {31, 119, 180}, {255, 127, 14}, {44, 160, 44},
                                 {214, 39, 40},   {148, 103, 189}, {140, 86, 75},  {227, 119, 194}, {127, 127, 127},
                                 {188, 189, 34},  {23, 190, 207},  {160, 160, 160}};
  plscmap0n(16);
  for (int i = 0; i < 13; ++i) plscol0(i, rgb[i][0], rgb[i][1], rgb[i][2]);
  // Viridis, sampled at nine points.
  static const double pos[9] = {0, 0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875, 1};
  static const double vr[9] = {0.267, 0.283, 0.230, 0.173, 0.128, 0.150, 0.316, 0.603, 0.993};
  static const double vg[9] = {0.005, 0.141, 0.322, 0.449, 0.567, 0.677, 0.787, 0.872, 0.906};
  static const double vb[9] = {0.329, 0.458, 0.546, 0.558, 0.551, 0.508, 0.409, 0.238, 0.144};
  plscmap1n(256);
  plscmap1l(1, 9, pos, vr, vg, vb, nullptr);
}

}  // namespace

int series_color(size_t i) { return 2 + static_cast<int>(i % 10); }

Range padded_range(const std::vector<double>& values, double margin, bool include_zero) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values)
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (include_zero) {
    lo = std::min(lo, 0.0);
    hi = std::max(hi, 0.0);
  }
  if (!std::isfinite(lo)) return {0, 1};
  if (hi - lo <= 1e-12 * std::max(1.0, std::fabs(hi))) {
    const double w = std::max(0.5, 0.1 * std::fabs(hi));
    return {lo - w, hi + w};
  }
  const double pad = margin * (hi - lo);
  Range r{lo - pad, hi + pad};
  if (include_zero && lo == 0.0) r.lo = 0.0;  // non-negative values: the axis starts at zero
  return r;
}

double nice_step(double span, double max_ticks) {
  if (!(span > 0) || !(max_ticks >= 1)) return 0;
  const double raw = span / max_ticks;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

Figure::Figure(const std::filesystem::path& png, int width, int height) : width_(width), height_(height) {
  out_ = std::make_unique<io::AtomicOutput>(png);
  plsexit(on_plplot_exit);
  if (!has_pngcairo())
    throw IoError(cat("cannot write ", png.string(),
                      ": PLplot has no pngcairo device (Debian: apt-get install plplot-driver-cairo)"));
  plmkstrm(&stream_);
  plsdev("pngcairo");
  plsfnam(out_->temp_path().c_str());
  plspage(0, 0, width, height, 0, 0);
  set_palette();
  plinit();
  open_ = true;
  pladv(0);
  char_scale(1.0);
  plfont(1);
  // Plain decimals on the axes (no "(x10^-2)" factor) up to 5 digits.
  plsxax(5, 0);
  plsyax(5, 0);
}

Figure::~Figure() {
  if (open_) {
    plsstrm(stream_);
    plend1();
  }
}

void Figure::panel(const Panel& p) {
  plsstrm(stream_);
  if (p.equal_aspect) {
    const double aspect = (p.y.hi - p.y.lo) / (p.x.hi - p.x.lo);
    plvpas(p.left, p.right, p.bottom, p.top, aspect);
  } else {
    plvpor(p.left, p.right, p.bottom, p.top);
  }
  plwind(p.x.lo, p.x.hi, p.y.lo, p.y.hi);
  plcol0(kBlack);
  plwidth(1.0);
  plbox(p.xlog ? "bcnstl" : "bcnst", p.xtick, 0, p.ynumbers ? "bcnstv" : "bcst", p.ytick, 0);
  plmtex("b", 2.8, 0.5, 0.5, p.xlabel.c_str());
  if (!p.ylabel.empty()) plmtex("l", p.ynumbers ? 5.2 : 1.2, 0.5, 0.5, p.ylabel.c_str());
  if (!p.title.empty()) {
    char_scale(p.title_scale);
    plmtex("t", p.subtitle.empty() ? 0.8 : 2.3, 0.5, 0.5, p.title.c_str());
    char_scale(1.0);
  }
  if (!p.subtitle.empty()) {
    char_scale(0.85);
    plmtex("t", 0.9, 0.5, 0.5, p.subtitle.c_str());
    char_scale(1.0);
  }
}

void Figure::page_title(const std::string& text) {
  plsstrm(stream_);
  plvpor(0, 1, 0, 1);
  plwind(0, 1, 0, 1);
  plcol0(kBlack);
  char_scale(1.2);
  plptex(0.5, 1.0 - 40.0 / height_, 1, 0, 0.5, text.c_str());
  char_scale(1.0);
}

namespace {
// plline over each run of finite points (a NaN, e.g. an energy without units, breaks the line).
void finite_lines(const std::vector<double>& x, const std::vector<double>& y) {
  const size_t n = std::min(x.size(), y.size());
  size_t a = 0;
  while (a < n) {
    while (a < n && !(std::isfinite(x[a]) && std::isfinite(y[a]))) ++a;
    size_t b = a;
    while (b < n && std::isfinite(x[b]) && std::isfinite(y[b])) ++b;
    if (b - a >= 2) plline(static_cast<PLINT>(b - a), x.data() + a, y.data() + a);
    a = b;
  }
}
}  // namespace

void Figure::line(const std::vector<double>& x, const std::vector<double>& y, int color, double width, int style) {
  plcol0(color);
  plwidth(width);
  pllsty(style);
  finite_lines(x, y);
  pllsty(1);
  plwidth(1.0);
}

void Figure::line_cmap1(const std::vector<double>& x, const std::vector<double>& y, double value, double width) {
  plcol1(std::clamp(value, 0.0, 1.0));
  plwidth(width);
  finite_lines(x, y);
  plwidth(1.0);
}

void Figure::markers(const std::vector<double>& x, const std::vector<double>& y, int color, const std::string& shape,
                     double radius) {
  // World units per pixel in the current viewport.
  PLFLT wx0, wx1, wy0, wy1, vx0, vx1, vy0, vy1;
  plgvpw(&wx0, &wx1, &wy0, &wy1);
  plgvpd(&vx0, &vx1, &vy0, &vy1);
  const double sx = (wx1 - wx0) / ((vx1 - vx0) * width_), sy = (wy1 - wy0) / ((vy1 - vy0) * height_);
  plcol0(color);
  constexpr int kSides = 24;
  for (size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    if (shape == "square") {
      const double a = 0.85 * radius;
      PLFLT px[4] = {x[i] - a * sx, x[i] + a * sx, x[i] + a * sx, x[i] - a * sx};
      PLFLT py[4] = {y[i] - a * sy, y[i] - a * sy, y[i] + a * sy, y[i] + a * sy};
      plfill(4, px, py);
    } else {
      PLFLT px[kSides], py[kSides];
      for (int k = 0; k < kSides; ++k) {
        px[k] = x[i] + radius * sx * std::cos(2 * M_PI * k / kSides);
        py[k] = y[i] + radius * sy * std::sin(2 * M_PI * k / kSides);
      }
      plfill(kSides, px, py);
    }
  }
}

void Figure::discs(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& radius,
                   const std::vector<double>& value01) {
  constexpr int kSides = 20;
  double px[kSides], py[kSides];
  for (size_t i = 0; i < x.size(); ++i) {
    for (int k = 0; k < kSides; ++k) {
      const double a = 2 * M_PI * k / kSides;
      px[k] = x[i] + radius[i] * std::cos(a);
      py[k] = y[i] + radius[i] * std::sin(a);
    }
    plcol1(std::clamp(value01[i], 0.0, 1.0));
    plfill(kSides, px, py);
  }
}

void Figure::text(double x, double y, const std::string& s, double just, double scale) {
  plcol0(kBlack);
  char_scale(scale);
  plptex(x, y, 1, 0, just, s.c_str());
  char_scale(1.0);
}

void Figure::vertical_text(double x, double y, const std::string& s, double scale) {
  plcol0(kBlack);
  char_scale(scale);
  plptex(x, y, 0, 1, 0.5, s.c_str());
  char_scale(1.0);
}

void Figure::text_page(double x, double y, const std::string& s, double scale) {
  plvpor(0, 1, 0, 1);
  plwind(0, 1, 0, 1);
  plcol0(kBlack);
  char_scale(scale);
  plptex(x, y, 1, 0, 0.5, s.c_str());
  char_scale(1.0);
}

void Figure::legend(const std::vector<LegendEntry>& entries, const std::string& corner, double scale) {
  if (entries.empty()) return;
  const PLINT n = static_cast<PLINT>(entries.size());
  std::vector<PLINT> opt(n), text_colors(n), line_colors(n), line_styles(n), symbol_colors(n), symbol_numbers(n),
      box_colors(n, 0), box_patterns(n, 0);
  std::vector<PLFLT> line_widths(n, 2.0), symbol_scales(n, 0.7), box_scales(n, 0.0), box_widths(n, 0.0);
  std::vector<const char*> text(n), symbols(n);
  for (PLINT i = 0; i < n; ++i) {
    const LegendEntry& e = entries[i];
    opt[i] = (e.line ? PL_LEGEND_LINE : 0) | (e.symbol.empty() ? 0 : PL_LEGEND_SYMBOL);
    if (opt[i] == 0) opt[i] = PL_LEGEND_NONE;
    text_colors[i] = kBlack;
    line_colors[i] = e.color;
    line_styles[i] = e.line_style;
    symbol_colors[i] = e.color;
    symbol_numbers[i] = 1;
    text[i] = e.text.c_str();
    symbols[i] = e.symbol.empty() ? "" : e.symbol.c_str();
  }
  const PLINT position = PL_POSITION_INSIDE | PL_POSITION_VIEWPORT | PL_POSITION_TOP |
                         (corner == "tl" ? PL_POSITION_LEFT : PL_POSITION_RIGHT);
  PLFLT w = 0, h = 0;
  char_scale(1.0);
  pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, position, 0.015, 0.03, 0.05, 0, kGrey, 1, 0, 0, n,
           opt.data(), 0.8, kText * scale, 2.0, 0.0, text_colors.data(), text.data(), box_colors.data(), box_patterns.data(),
           box_scales.data(), box_widths.data(), line_colors.data(), line_styles.data(), line_widths.data(),
           symbol_colors.data(), symbol_scales.data(), symbol_numbers.data(), symbols.data());
  char_scale(1.0);
}

void Figure::colorbar(double left, double right, double bottom, double top, double lo, double hi,
                      const std::string& label) {
  if (!(hi > lo)) hi = lo + 1;
  plvpor(left, right, bottom, top);
  plwind(0, 1, lo, hi);
  constexpr int kSteps = 128;
  for (int k = 0; k < kSteps; ++k) {
    const double a = lo + (hi - lo) * k / kSteps, b = lo + (hi - lo) * (k + 1) / kSteps;
    PLFLT px[4] = {0, 1, 1, 0}, py[4] = {a, a, b, b};
    plcol1((k + 0.5) / kSteps);
    plfill(4, px, py);
  }
  plcol0(kBlack);
  char_scale(0.85);
  plbox("bc", 0, 0, "bcmtv", 0, 0);
  plmtex("r", 4.6, 0.5, 0.5, label.c_str());
  char_scale(1.0);
}

void Figure::finish() {
  plsstrm(stream_);
  plend1();
  open_ = false;
  out_->commit();
}

}  // namespace idem::io::plot
