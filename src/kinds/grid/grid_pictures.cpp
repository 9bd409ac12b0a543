#include "kinds/grid/grid_pictures.hpp"

#include <cairo.h>
#include <fcntl.h>
#include <gif_lib.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include "report/canvas.hpp"

namespace rarl {
namespace {

namespace fs = std::filesystem;

void draw_frame(cairo_t* cr, const GridTask& t, const GridFrame& f) {
  const double c = kCellPixels;
  for (int cell = 0; cell < t.num_cells(); ++cell) {
    const Cell at = t.cell_coords(cell);
    const StateId s = t.state_at(cell);
    set(cr, !t.is_open(cell) ? kObstacleColour : t.terminal(s) ? kTerminalColour : kFreeColour);
    cairo_rectangle(cr, at.col * c, at.row * c, c, c);
    cairo_fill(cr);
    if (t.is_open(cell)) {
      cairo_set_source_rgb(cr, 0.75, 0.75, 0.75);
      cairo_set_line_width(cr, 1);
      cairo_rectangle(cr, at.col * c + 0.5, at.row * c + 0.5, c - 1, c - 1);
      cairo_stroke(cr);
      if (t.is_designated(s)) {  // the correct product: a dark frame inside the light blue
        cairo_set_source_rgb(cr, 0.1, 0.3, 0.6);
        cairo_set_line_width(cr, 2);
        cairo_rectangle(cr, at.col * c + 3, at.row * c + 3, c - 6, c - 6);
        cairo_stroke(cr);
      }
    }
  }
  auto centre = [&](int cell) {
    const Cell at = t.cell_coords(cell);
    return std::pair{(at.col + 0.5) * c, (at.row + 0.5) * c};
  };
  auto path = [&](const std::vector<int>& cells, Rgb colour, double offset) {
    if (cells.size() < 2) return;
    set(cr, colour, 0.55);
    cairo_set_line_width(cr, c * 0.12);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    for (size_t i = 0; i < cells.size(); ++i) {
      const auto [x, y] = centre(cells[i]);
      if (i == 0) cairo_move_to(cr, x + offset, y + offset);
      else cairo_line_to(cr, x + offset, y + offset);
    }
    cairo_stroke(cr);
  };
  // The paths sit a little apart so that a shared corridor shows both.
  path(f.robot_path, kRobotColour, -c * 0.12);
  path(f.human_path, kHumanColour, c * 0.12);
  cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
  for (int cell = 0; cell < t.num_cells(); ++cell) {
    if (!t.is_open(cell)) continue;
    const Cell at = t.cell_coords(cell);
    text(cr, at.col * c + 3, at.row * c + 12, std::to_string(t.state_at(cell)), 10);
  }
  auto agent = [&](const std::vector<int>& cells, bool on_grid, Rgb colour) {
    if (cells.empty() || !on_grid) return;
    const auto [x, y] = centre(cells.back());
    set(cr, colour);
    cairo_arc(cr, x, y + c * 0.08, c * 0.28, 0, 2 * M_PI);
    cairo_fill(cr);
  };
  agent(f.robot_path, f.robot_on_grid, kRobotColour);
  agent(f.human_path, f.human_on_grid, kHumanColour);
}

}  // namespace

void render_frame(const GridTask& task, const GridFrame& frame, const fs::path& path) {
  Canvas canvas(path, task.cols * kCellPixels, task.rows * kCellPixels);
  draw_frame(canvas.cr(), task, frame);
  canvas.finish();
}

std::vector<uint8_t> frame_rgb(const GridTask& task, const GridFrame& frame) {
  const int w = task.cols * kCellPixels, h = task.rows * kCellPixels;
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  cairo_t* cr = cairo_create(surface);
  draw_frame(cr, task, frame);
  cairo_destroy(cr);
  cairo_surface_flush(surface);
  std::vector<uint8_t> rgb(static_cast<size_t>(w) * h * 3);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int y = 0; y < h; ++y) {
    const auto* px = reinterpret_cast<const uint32_t*>(data + y * stride);
    for (int x = 0; x < w; ++x) {
      uint8_t* out = &rgb[(static_cast<size_t>(y) * w + x) * 3];
      out[0] = (px[x] >> 16) & 0xFF, out[1] = (px[x] >> 8) & 0xFF, out[2] = px[x] & 0xFF;
    }
  }
  cairo_surface_destroy(surface);
  return rgb;
}

void write_gif(const GridTask& task, const std::vector<GridFrame>& frames, const fs::path& path, int delay_cs) {
  const int w = task.cols * kCellPixels, h = task.rows * kCellPixels;
  // A fixed palette: the picture's colours, the agents' colours blended on white and light
  // blue (their paths), and greys for text; each pixel takes the nearest.
  std::vector<Rgb> palette = {kFreeColour, kObstacleColour, kTerminalColour, kRobotColour, kHumanColour};
  for (double a : {0.3, 0.55, 0.8})
    for (Rgb base : {kFreeColour, kTerminalColour})
      for (Rgb c : {kRobotColour, kHumanColour})
        palette.push_back({static_cast<unsigned char>(base.r + (c.r - base.r) * a),
                           static_cast<unsigned char>(base.g + (c.g - base.g) * a),
                           static_cast<unsigned char>(base.b + (c.b - base.b) * a)});
  for (int g = 32; g < 256; g += 32) palette.push_back({static_cast<unsigned char>(g), static_cast<unsigned char>(g), static_cast<unsigned char>(g)});
  palette.push_back({26, 77, 153});  // the designated terminal's frame
  while (palette.size() < 64) palette.push_back({255, 255, 255});

  std::vector<GifColorType> colours(palette.size());
  for (size_t i = 0; i < palette.size(); ++i) colours[i] = {palette[i].r, palette[i].g, palette[i].b};
  ColorMapObject* map = GifMakeMapObject(static_cast<int>(colours.size()), colours.data());
  const std::string tmp = path.string() + ".tmp";
  int error = 0;
  // giflib's EGifOpenFileName creates the file with mode 0600; opened here, it gets the usual
  // 0666 less the umask, as every other picture does.
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0666);
  GifFileType* gif = fd < 0 ? nullptr : EGifOpenFileHandle(fd, &error);
  if (fd >= 0 && !gif) ::close(fd);
  if (!gif) {
    GifFreeMapObject(map);
    throw std::runtime_error("cannot write " + path.string() + ": " + GifErrorString(error));
  }
  EGifSetGifVersion(gif, true);
  bool ok = EGifPutScreenDesc(gif, w, h, 8, 0, map) == GIF_OK;
  // Loop for ever (the NETSCAPE2.0 application extension).
  const unsigned char loop[] = {1, 0, 0};
  ok = ok && EGifPutExtensionLeader(gif, APPLICATION_EXT_FUNC_CODE) == GIF_OK &&
       EGifPutExtensionBlock(gif, 11, "NETSCAPE2.0") == GIF_OK && EGifPutExtensionBlock(gif, 3, loop) == GIF_OK &&
       EGifPutExtensionTrailer(gif) == GIF_OK;

  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  std::vector<GifPixelType> line(w);
  for (size_t k = 0; k < frames.size() && ok; ++k) {
    cairo_t* cr = cairo_create(surface);
    draw_frame(cr, task, frames[k]);
    cairo_destroy(cr);
    cairo_surface_flush(surface);
    GraphicsControlBlock gcb{};
    gcb.DelayTime = k + 1 == frames.size() ? delay_cs * 4 : delay_cs;  // rest on the last frame
    gcb.TransparentColor = NO_TRANSPARENT_COLOR;
    GifByteType ext[4];
    EGifGCBToExtension(&gcb, ext);
    ok = EGifPutExtension(gif, GRAPHICS_EXT_FUNC_CODE, 4, ext) == GIF_OK && EGifPutImageDesc(gif, 0, 0, w, h, false, nullptr) == GIF_OK;
    const unsigned char* data = cairo_image_surface_get_data(surface);
    const int stride = cairo_image_surface_get_stride(surface);
    for (int y = 0; y < h && ok; ++y) {
      const auto* px = reinterpret_cast<const uint32_t*>(data + y * stride);
      for (int x = 0; x < w; ++x) {
        const int r = (px[x] >> 16) & 0xFF, g = (px[x] >> 8) & 0xFF, b = px[x] & 0xFF;
        int best = 0, best_d = 1 << 30;
        for (size_t i = 0; i < palette.size(); ++i) {
          const int d = (r - palette[i].r) * (r - palette[i].r) + (g - palette[i].g) * (g - palette[i].g) +
                        (b - palette[i].b) * (b - palette[i].b);
          if (d < best_d) best_d = d, best = static_cast<int>(i);
        }
        line[x] = static_cast<GifPixelType>(best);
      }
      ok = EGifPutLine(gif, line.data(), w) == GIF_OK;
    }
  }
  cairo_surface_destroy(surface);
  ok = EGifCloseFile(gif, &error) == GIF_OK && ok;
  GifFreeMapObject(map);
  if (!ok) throw std::runtime_error("cannot write " + path.string());
  fs::rename(tmp, path);
}

}  // namespace rarl
