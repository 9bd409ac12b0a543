// The pictures: valid files of the expected size whose pixels show the agents' colours at the
// expected cells.
#include <gtest/gtest.h>
#include <cairo.h>
#include <gif_lib.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "kinds/grid/grid_frames.hpp"
#include "kinds/grid/grid_pictures.hpp"
#include "report/canvas.hpp"
#include "report/returns_plot.hpp"
#include "temp_folder.hpp"
#include "test_tasks.hpp"

namespace rarl {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = testing::temp_root() / "rarl_pictures";
  fs::create_directories(dir);
  return dir / name;
}

struct Image {
  explicit Image(const fs::path& png) : surface(cairo_image_surface_create_from_png(png.c_str())) {}
  ~Image() { cairo_surface_destroy(surface); }
  bool ok() const { return cairo_surface_status(surface) == CAIRO_STATUS_SUCCESS; }
  int width() const { return cairo_image_surface_get_width(surface); }
  int height() const { return cairo_image_surface_get_height(surface); }
  Rgb at(int x, int y) const {
    const auto* row = cairo_image_surface_get_data(surface) + y * cairo_image_surface_get_stride(surface);
    const uint32_t p = reinterpret_cast<const uint32_t*>(row)[x];
    return {static_cast<unsigned char>(p >> 16), static_cast<unsigned char>(p >> 8), static_cast<unsigned char>(p)};
  }
  cairo_surface_t* surface;
};

void expect_colour(const Image& img, int x, int y, Rgb want, const char* what) {
  const Rgb got = img.at(x, y);
  EXPECT_NEAR(got.r, want.r, 8) << what;
  EXPECT_NEAR(got.g, want.g, 8) << what;
  EXPECT_NEAR(got.b, want.b, 8) << what;
}

// The centre of a state's cell, where an agent's circle sits (a little below the id).
std::pair<int, int> centre(const GridTask& t, StateId s) {
  const Cell c = t.cell_coords(t.cell_of(s));
  return {c.col * kCellPixels + kCellPixels / 2, c.row * kCellPixels + kCellPixels / 2 + 4};
}

TEST(GridPictures, GridFrameShowsAgentsObstaclesAndTerminals) {
  const GridTask t = testing::workcell();
  const std::vector<GridMove> moves = {{0, Agent::human, 2, 12}, {0, Agent::robot, 1, 2}, {1, Agent::human, 12, 13}};
  const std::vector<GridFrame> frames = episode_frames(t, moves, true);
  ASSERT_EQ(frames.size(), 3u);  // the start and two time steps
  const fs::path png = scratch("frame.png");
  render_frame(t, frames.back(), png);
  const Image img(png);
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(img.width(), 7 * kCellPixels);
  EXPECT_EQ(img.height(), 15 * kCellPixels);
  const auto [rx, ry] = centre(t, 2);  // the robot moved 1 -> 2
  expect_colour(img, rx, ry, kRobotColour, "robot on state 2");
  const auto [hx, hy] = centre(t, 13);  // the human moved 2 -> 12 -> 13
  expect_colour(img, hx, hy, kHumanColour, "human on state 13");
  expect_colour(img, 5, 5, kObstacleColour, "obstacle at row 1, col 1");
  const Cell ten = t.cell_coords(t.cell_of(10));
  expect_colour(img, ten.col * kCellPixels + 30, ten.row * kCellPixels + 32, kTerminalColour, "terminal 10");
  const Cell five = t.cell_coords(t.cell_of(5));
  expect_colour(img, five.col * kCellPixels + 30, five.row * kCellPixels + 32, kFreeColour, "free state 5");
}

TEST(GridPictures, SvgIsWritten) {
  const fs::path svg = scratch("frame.svg");
  render_frame(testing::workcell(), episode_frames(testing::workcell(), {}, true).front(), svg);
  std::ifstream in(svg);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_NE(text.find("width=\"280"), std::string::npos) << text.substr(0, 300);
}

TEST(GridPictures, GifHasAFramePerStep) {
  const GridTask t = testing::workcell();
  const std::vector<GridMove> moves = {{0, Agent::robot, 1, 2}, {1, Agent::robot, 2, 12}, {2, Agent::robot, 12, 13}};
  const std::vector<GridFrame> frames = episode_frames(t, moves, false);
  const fs::path gif = scratch("episode.gif");
  write_gif(t, frames, gif);
  std::ifstream in(gif, std::ios::binary);
  std::string head(6, '\0');
  in.read(head.data(), 6);
  EXPECT_EQ(head, "GIF89a");
  int error = 0;
  GifFileType* g = DGifOpenFileName(gif.c_str(), &error);
  ASSERT_NE(g, nullptr);
  ASSERT_EQ(DGifSlurp(g), GIF_OK);
  EXPECT_EQ(g->ImageCount, 4);
  EXPECT_EQ(g->SWidth, 7 * kCellPixels);
  EXPECT_EQ(g->SHeight, 15 * kCellPixels);
  // The last frame: the robot's red circle on state 13.
  const SavedImage& last = g->SavedImages[g->ImageCount - 1];
  const auto [x, y] = centre(t, 13);
  const GifColorType c = g->SColorMap->Colors[last.RasterBits[y * g->SWidth + x]];
  EXPECT_EQ(c.Red, kRobotColour.r);
  EXPECT_EQ(c.Green, kRobotColour.g);
  DGifCloseFile(g, &error);
  // Readable by others as every picture is (giflib alone made it 0600).
  const mode_t old_mask = umask(022);
  write_gif(t, frames, gif);
  umask(old_mask);
  EXPECT_EQ(fs::status(gif).permissions() & fs::perms::all, fs::perms(0644));
}

// Axis ticks are whole multiples of their step: none reads "-0" (an axis starting just below
// zero printed one) or drifts by the rounding errors of adding the step up.
TEST(Charts, TicksAreWholeMultiplesOfTheirStep) {
  auto labels = [](const std::vector<double>& t) {
    std::vector<std::string> out;
    for (double x : t) out.push_back(fmt::format("{:g}", x));
    return out;
  };
  EXPECT_EQ(labels(ticks(-0.4, 1.0)), (std::vector<std::string>{"0", "0.5", "1"}));
  EXPECT_EQ(labels(ticks(-3.0, 0.0)), (std::vector<std::string>{"-3", "-2", "-1", "0"}));
  EXPECT_EQ(labels(ticks(0.0, 3.0, 30)), (std::vector<std::string>{"0", "0.2", "0.4", "0.6", "0.8", "1", "1.2", "1.4", "1.6",
                                                                    "1.8", "2", "2.2", "2.4", "2.6", "2.8", "3"}));
  // An axis of whole numbers (operations, episodes) never reads 10.5.
  EXPECT_EQ(labels(ticks(4.9, 6.1)), (std::vector<std::string>{"5", "5.2", "5.4", "5.6", "5.8", "6"}));
  EXPECT_EQ(labels(ticks(4.9, 6.1, 6, 1.0)), (std::vector<std::string>{"5", "6"}));
}

TEST(GridPictures, Figure3DrawsBothAgentsColours) {
  ReturnSeries s;
  for (int i = 0; i < 300; ++i) {
    s.robot.push_back(-100 + i * 0.3);
    s.human.push_back(-150 + i * 0.45);
  }
  const fs::path png = scratch("figure3.png");
  plot_returns(s, png, 600, 400);
  const Image img(png);
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(img.width(), 600);
  EXPECT_EQ(img.height(), 400);
  int red = 0, green = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const Rgb p = img.at(x, y);
      red += p.r == kRobotColour.r && p.g == kRobotColour.g && p.b == kRobotColour.b;
      green += p.r == kHumanColour.r && p.g == kHumanColour.g && p.b == kHumanColour.b;
    }
  EXPECT_GT(red, 200);  // the mean line and the legend
  EXPECT_GT(green, 200);
}

}  // namespace
}  // namespace rarl
