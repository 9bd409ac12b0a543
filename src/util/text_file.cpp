#include "util/text_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "util/input_error.hpp"

namespace rarl {

std::string read_text_file(const std::string& path, std::string_view kind) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError({path, 0, 0}, "is a directory", "expected a " + std::string(kind) + " file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, 0}, std::string("cannot open: ") + std::strerror(errno), "expected a readable " + std::string(kind) + " file");
  // Read one byte past the limit so a device such as /dev/zero cannot make us read forever.
  std::string text(kMaxInputFileBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<size_t>(in.gcount()));
  if (text.size() > kMaxInputFileBytes)
    throw InputError({path, 0, 0}, "is larger than 1 MiB", "expected a " + std::string(kind) + " file of a few kilobytes");
  return text;
}

// Length of the UTF-8 sequence starting at s[i], or 0 when it is malformed.
static size_t utf8_length(std::string_view s, size_t i) {
  const auto b = static_cast<unsigned char>(s[i]);
  size_t n = b < 0x80 ? 1 : (b >> 5) == 0x6 ? 2 : (b >> 4) == 0xE ? 3 : (b >> 3) == 0x1E ? 4 : 0;
  if (n == 0 || i + n > s.size()) return 0;
  for (size_t k = 1; k < n; ++k)
    if ((static_cast<unsigned char>(s[i + k]) >> 6) != 0x2) return 0;
  return n;
}

void check_text(std::string_view text, const std::string& source) {
  if (text.empty()) throw InputError({source, 0, 0}, "the file is empty", "expected a YAML text");
  int line = 1, column = 1;
  for (size_t i = 0; i < text.size();) {
    const size_t n = text[i] == '\0' ? 0 : utf8_length(text, i);
    if (n == 0) {
      char byte[8];
      std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned char>(text[i]));
      throw InputError({source, line, column}, std::string("the file is binary, not text: byte ") + byte,
                       "expected a UTF-8 YAML text");
    }
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
    i += n;
  }
}

std::vector<std::string> yaml_files_in(const std::string& folder) {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(folder))
    if (e.path().extension() == ".yaml") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw InputError({folder, 0, 0}, "holds no .yaml task files", "expected a task file, or a folder of assembly task files");
  return files;
}

}  // namespace rarl
