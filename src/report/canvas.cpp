#include "report/canvas.hpp"

#include <cairo-svg.h>

#include <cmath>
#include <stdexcept>

namespace rarl {

namespace fs = std::filesystem;

void set(cairo_t* cr, Rgb c, double alpha) { cairo_set_source_rgba(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, alpha); }

Canvas::Canvas(const fs::path& path, int width, int height) : path_(path), tmp_(path.string() + ".tmp") {
  svg_ = path.extension() == ".svg";
  surface_ = svg_ ? cairo_svg_surface_create(tmp_.c_str(), width, height) : cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
  cr_ = cairo_create(surface_);
}

Canvas::~Canvas() {
  if (cr_) cairo_destroy(cr_);
  if (surface_) cairo_surface_destroy(surface_);
}

void Canvas::finish() {
  cairo_destroy(cr_);
  cr_ = nullptr;
  cairo_status_t status = CAIRO_STATUS_SUCCESS;
  if (!svg_) status = cairo_surface_write_to_png(surface_, tmp_.c_str());
  cairo_surface_finish(surface_);
  if (status == CAIRO_STATUS_SUCCESS) status = cairo_surface_status(surface_);
  cairo_surface_destroy(surface_);
  surface_ = nullptr;
  if (status != CAIRO_STATUS_SUCCESS) throw std::runtime_error("cannot write " + path_.string() + ": " + cairo_status_to_string(status));
  fs::rename(tmp_, path_);
}

void text(cairo_t* cr, double x, double y, const std::string& s, double size, bool centre) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_move_to(cr, centre ? x - e.width / 2 - e.x_bearing : x, centre ? y - e.height / 2 - e.y_bearing : y);
  cairo_show_text(cr, s.c_str());
}

double text_width(cairo_t* cr, const std::string& s, double size) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

std::vector<double> ticks(double lo, double hi, int target, double min_step) {
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10, std::floor(std::log10(raw)));
  const double step = std::max(min_step, raw / mag < 2 ? 2 * mag : raw / mag < 5 ? 5 * mag : 10 * mag);
  // Whole multiples of the step, so that no tick drifts (0.30000000000000004) and none is -0.
  std::vector<double> out;
  for (auto k = static_cast<long long>(std::ceil(lo / step - 1e-9)); k * step <= hi + 1e-9; ++k) out.push_back(k == 0 ? 0.0 : k * step);
  return out;
}

}  // namespace rarl
