#pragma once
// Where tests write: a folder of this test process's own under the system's temporary folder,
// made on first use and removed, with everything in it, when the process ends, so a test run
// leaves nothing behind (the process id keeps parallel test processes apart).
#include <filesystem>
#include <string>

namespace rarl::testing {

const std::filesystem::path& temp_root();

// A file's whole contents ("" when it cannot be read): checkpoints compared byte for byte.
std::string file_bytes(const std::filesystem::path& p);

}  // namespace rarl::testing
