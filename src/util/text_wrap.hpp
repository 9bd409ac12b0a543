#pragma once
// Plain text for terminals.
#include <cstddef>
#include <string>

namespace rarl {

// Word-wraps a paragraph to `width` columns; every line ends with a newline.
std::string wrap(const std::string& text, size_t width);

}  // namespace rarl
