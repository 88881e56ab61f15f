// A thin layer over PLplot's C API (pngcairo device) for the tools' figures (analyze's, edt-build's
// size distribution): one Figure is one
// PNG, written under a temporary name and renamed when finished (io::AtomicOutput). Panels are
// placed in normalised page coordinates; cmap0 holds a fixed palette (0 white background, 1 black,
// then ten distinct colours), cmap1 a perceptually ordered ramp (viridis) for continuous values.
// PLplot keeps global state, so figures are drawn one at a time, from one thread. PLplot itself is
// a private dependency of lib/io: callers see only this header.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "idem/io/atomic_output.hpp"

namespace idem::io::plot {

inline constexpr int kBlack = 1;
inline constexpr int kGrey = 12;
// Distinct line and marker colours (cmap0 indices 2-11), cycling.
int series_color(size_t i);

struct Range {
  double lo = 0, hi = 1;
};
// [min, max] of the finite values with a relative margin; a flat or empty set gets a unit width.
Range padded_range(const std::vector<double>& values, double margin = 0.05, bool include_zero = false);

// Where a panel sits on the page (normalised 0-1 coordinates) and what it shows.
struct Panel {
  double left = 0.1, right = 0.95, bottom = 0.1, top = 0.9;  // viewport box on the page
  Range x, y;                                                // world coordinates
  std::string xlabel, ylabel, title;
  bool equal_aspect = false;  // same length per unit along x and y (inside the box)
  double xtick = 0, ytick = 0;  // major tick spacing in world units (0: PLplot chooses)
  bool ynumbers = true;         // numeric labels on the y axis
  bool xlog = false;            // x values are log10 of the quantity; the axis is labelled 10^n
  double title_scale = 1.0;
  std::string subtitle;  // a smaller second line under the title
};

// A round tick spacing (1, 2 or 5 × 10^k) giving at most `max_ticks` intervals over `span`.
double nice_step(double span, double max_ticks);

struct LegendEntry {
  std::string text;
  int color = kBlack;
  bool line = true;
  int line_style = 1;    // PLplot line style (1 solid, 2+ dashed)
  std::string symbol;    // a glyph for a marker entry ("" for none)
};

class Figure {
 public:
  // Opens `png` (width × height pixels) for drawing. IoError if the pngcairo device is missing.
  Figure(const std::filesystem::path& png, int width, int height);
  int width() const { return width_; }
  int height() const { return height_; }
  ~Figure();
  Figure(const Figure&) = delete;
  Figure& operator=(const Figure&) = delete;

  // Draws the axes box, ticks, labels and title of a panel and makes it current.
  void panel(const Panel& p);
  // A title over the whole page.
  void page_title(const std::string& text);

  void line(const std::vector<double>& x, const std::vector<double>& y, int color, double width = 1.5,
            int style = 1);
  // A line in cmap1 colour at `value` in [0, 1].
  void line_cmap1(const std::vector<double>& x, const std::vector<double>& y, double value, double width = 1.0);
  // Filled markers centred exactly on the points: "circle" or "square", `radius` in pixels.
  void markers(const std::vector<double>& x, const std::vector<double>& y, int color, const std::string& shape,
               double radius = 7.0);
  // Filled circles of the given radii (world units; meant for equal-aspect panels) in cmap1 colours.
  void discs(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& radius,
             const std::vector<double>& value01);
  // Text at world coordinates, left-justified (just = 0) to right-justified (1).
  void text(double x, double y, const std::string& s, double just = 0.0, double scale = 1.0);
  // Text reading upwards, centred at world (x, y).
  void vertical_text(double x, double y, const std::string& s, double scale = 1.0);
  // Text centred at normalised page coordinates (x, y); the current panel is lost.
  void text_page(double x, double y, const std::string& s, double scale = 1.0);
  // A legend inside the current panel at its top-left (corner "tl") or top-right ("tr").
  void legend(const std::vector<LegendEntry>& entries, const std::string& corner = "tr", double scale = 0.85);
  // A vertical colour bar for cmap1 over [lo, hi] in the page box [left, right] × [bottom, top]
  // (normalised page coordinates), labelled on its right.
  void colorbar(double left, double right, double bottom, double top, double lo, double hi, const std::string& label);

  // Ends the drawing and renames the PNG to its final name.
  void finish();

 private:
  std::unique_ptr<AtomicOutput> out_;
  int stream_ = -1;
  int width_ = 0, height_ = 0;
  bool open_ = false;
};

}  // namespace idem::io::plot
