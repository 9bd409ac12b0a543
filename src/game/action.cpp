#include "game/action.hpp"

#include <string>

#include "util/input_error.hpp"

namespace rarl {

char letter_of(Action a) { return "UDLRW"[static_cast<int>(a)]; }

std::optional<Action> action_from_letter(char c) {
  switch (c) {
    case 'U': case 'u': return Action::up;
    case 'D': case 'd': return Action::down;
    case 'L': case 'l': return Action::left;
    case 'R': case 'r': return Action::right;
    case 'W': case 'w': return Action::wait;
    default: return std::nullopt;
  }
}

std::vector<Action> parse_actions(std::string_view letters, std::string_view source) {
  std::vector<Action> out;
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
