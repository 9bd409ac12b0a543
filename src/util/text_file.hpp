#pragma once
// Reading the small text files users hand us (tasks, configs) with clear errors for the ways
// that goes wrong: a missing file, a directory, a huge or endless file, an empty or binary one.
#include <string>
#include <string_view>
#include <vector>

namespace rarl {

inline constexpr size_t kMaxInputFileBytes = 1 << 20;

// Reads at most kMaxInputFileBytes; `kind` names the file in messages ("task", "config").
std::string read_text_file(const std::string& path, std::string_view kind);

// Throws InputError when `text` is empty, holds a NUL byte or is not UTF-8.
void check_text(std::string_view text, const std::string& source);

// The .yaml files of a folder of task files, in name order; an InputError naming the folder
// when it holds none.
std::vector<std::string> yaml_files_in(const std::string& folder);

}  // namespace rarl
