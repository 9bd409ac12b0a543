#pragma once
// What the HTML reports share.
#include <string>

namespace rarl {

// Text as HTML shows it: <, > and & escaped.
inline std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return out;
}

}  // namespace rarl
