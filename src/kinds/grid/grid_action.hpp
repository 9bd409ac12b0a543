#pragma once
// The actions of a grid agent and their letters (U D L R W), as the command line, scripts and the
// service write them.
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace rarl {

// The five actions of both agents (case-study.md, section 2). The order is the network's.
enum class GridAction : uint8_t { up = 0, down = 1, left = 2, right = 3, wait = 4 };
inline constexpr int kGridActions = 5;
inline constexpr int kGridMoves = 4;  // the actions that try to change cell

char letter_of(GridAction a);
std::optional<GridAction> action_from_letter(char c);

// "DDR, RW" -> {down, down, right, right, wait}: letters U D L R W in either case; spaces and
// commas are ignored. Anything else is an InputError naming `source` and the column.
std::vector<GridAction> parse_actions(std::string_view letters, std::string_view source);

}  // namespace rarl
