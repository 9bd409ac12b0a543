#pragma once
// "Did you mean ...?" for misspelt keys and names.
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace rarl {

// Levenshtein distance between two short strings.
int edit_distance(std::string_view a, std::string_view b);

// The candidate nearest to `word` when it is close enough to be a plausible misspelling.
std::optional<std::string> nearest(std::string_view word, std::span<const std::string> candidates);

// "a, b or c"
std::string join_alternatives(std::span<const std::string> words, std::string_view last_sep = " or ");

}  // namespace rarl
