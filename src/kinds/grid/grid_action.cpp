#include "kinds/grid/grid_action.hpp"

#include <string>

#include "util/input_error.hpp"

namespace rarl {

char letter_of(GridAction a) { return "UDLRW"[static_cast<int>(a)]; }

std::optional<GridAction> action_from_letter(char c) {
  switch (c) {
    case 'U': case 'u': return GridAction::up;
    case 'D': case 'd': return GridAction::down;
    case 'L': case 'l': return GridAction::left;
    case 'R': case 'r': return GridAction::right;
    case 'W': case 'w': return GridAction::wait;
    default: return std::nullopt;
  }
}

std::vector<GridAction> parse_actions(std::string_view letters, std::string_view source) {
  std::vector<GridAction> out;
  for (size_t i = 0; i < letters.size(); ++i) {
    const char c = letters[i];
    if (c == ' ' || c == ',' || c == '\t') continue;
    const auto a = action_from_letter(c);
    if (!a)
      throw InputError({std::string(source), 0, 0},
                       "character " + std::to_string(i + 1) + " is '" + std::string(1, c) + "'",
                       "expected the letters U D L R W: up, down, left, right, wait");
    out.push_back(*a);
  }
  return out;
}

}  // namespace rarl
