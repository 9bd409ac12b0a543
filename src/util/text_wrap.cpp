#include "util/text_wrap.hpp"

#include <algorithm>

namespace rarl {

std::string wrap(const std::string& text, size_t width) {
  std::string out, line;
  size_t i = 0;
  while (i < text.size()) {
    const size_t end = std::min(text.find(' ', i), text.size());
    const std::string word = text.substr(i, end - i);
    if (!line.empty() && line.size() + 1 + word.size() > width) out += line + "\n", line.clear();
    line += (line.empty() ? "" : " ") + word;
    i = end + 1;
  }
  return line.empty() ? out : out + line + "\n";
}

}  // namespace rarl
