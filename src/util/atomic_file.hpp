#pragma once
// Files the program writes (checkpoints, metrics, reports) go to a temporary name first and are
// renamed into place, so an interrupted run never leaves a half-written file.
#include <filesystem>
#include <string_view>

namespace rarl {

void write_file_atomic(const std::filesystem::path& path, std::string_view bytes);

}  // namespace rarl
