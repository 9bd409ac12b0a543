#include "util/input_error.hpp"

namespace rarl {

std::string Location::str() const {
  std::string s = source;
  if (line > 0) {
    s.append(":").append(std::to_string(line));
    if (column > 0) s.append(":").append(std::to_string(column));
  }
  return s;
}

static std::string compose(const Location& where, const std::string& problem,
                           const std::string& expected) {
  std::string s = where.str();
  if (!s.empty()) s.append(": ");
  s.append(problem);
  if (!expected.empty()) s.append(" (").append(expected).append(")");
  return s;
}

InputError::InputError(Location where, std::string problem, std::string expected)
    : std::runtime_error(compose(where, problem, expected)),
      where_(std::move(where)),
      problem_(std::move(problem)),
      expected_(std::move(expected)) {}

}  // namespace rarl
