#pragma once
// The drawing helpers every picture shares: a cairo surface of the kind the file extension asks
// for (PNG or SVG), written to a temporary name and renamed into place; colours; text; ticks.
#include <cairo.h>

#include <filesystem>
#include <string>
#include <vector>

#include "report/colours.hpp"

namespace rarl {

void set(cairo_t* cr, Rgb c, double alpha = 1.0);

class Canvas {
 public:
  Canvas(const std::filesystem::path& path, int width, int height);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;
  cairo_t* cr() { return cr_; }
  void finish();  // writes the file; throws std::runtime_error when cairo cannot

 private:
  std::filesystem::path path_;
  std::string tmp_;
  bool svg_ = false;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

// Text with its left end (or, with `centre`, its middle) at (x, y).
void text(cairo_t* cr, double x, double y, const std::string& s, double size, bool centre = false);
double text_width(cairo_t* cr, const std::string& s, double size);

// Axis ticks at round numbers, at least `min_step` apart (1 for an axis of whole numbers, such as
// operations or episodes, which then never reads 10.5).
std::vector<double> ticks(double lo, double hi, int target = 6, double min_step = 0);

}  // namespace rarl
