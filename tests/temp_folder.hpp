#pragma once
// Where tests write: a folder of this test process's own under the system's temporary folder,
// made on first use and removed, with everything in it, when the process ends, so a test run
// leaves nothing behind (the process id keeps parallel test processes apart).
#include <filesystem>

namespace rarl::testing {

const std::filesystem::path& temp_root();

}  // namespace rarl::testing
