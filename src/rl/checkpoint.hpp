#pragma once
// The checkpoint file: named byte sections behind a header that records their sizes and a
// checksum, so a truncated or corrupted file is a clear error, never a crash.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace rarl {

using Sections = std::vector<std::pair<std::string, std::string>>;  // name, bytes

void write_checkpoint(const std::filesystem::path& path, const Sections& sections);  // atomic
// Throws InputError naming the file when it is missing, truncated or corrupt.
Sections read_checkpoint(const std::filesystem::path& path);
const std::string& section(const Sections& sections, const std::string& name, const std::filesystem::path& path);

}  // namespace rarl
