#pragma once
// The project's colours (0-255 RGB), shared by every picture and by the tests that read pixels.

namespace rarl {

struct Rgb {
  unsigned char r, g, b;
};
inline constexpr Rgb kRobotColour{215, 30, 30};
inline constexpr Rgb kHumanColour{30, 165, 50};
inline constexpr Rgb kObstacleColour{0, 0, 0};
inline constexpr Rgb kTerminalColour{173, 216, 240};
inline constexpr Rgb kFreeColour{255, 255, 255};

}  // namespace rarl
