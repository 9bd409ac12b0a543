#include "rl/checkpoint.hpp"

#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "util/atomic_file.hpp"
#include "util/fnv1a.hpp"
#include "util/input_error.hpp"

namespace rarl {
namespace {

constexpr std::string_view kMagic = "RARL-CHECKPOINT 1\n";

[[noreturn]] void corrupt(const std::filesystem::path& path, const std::string& what) {
  throw InputError({path.string(), 0, 0}, what, "expected a checkpoint written by rarl train");
}

}  // namespace

void write_checkpoint(const std::filesystem::path& path, const Sections& sections) {
  nlohmann::json header;
  header["sections"] = nlohmann::json::array();
  uint64_t h = fnv1a("");
  for (const auto& [name, bytes] : sections) {
    header["sections"].push_back({{"name", name}, {"size", bytes.size()}});
    h = fnv1a(bytes, h);
  }
  header["fnv1a"] = fmt::format("{:016x}", h);
  std::string out(kMagic);
  out += header.dump() + "\n";
  for (const auto& s : sections) out += s.second;
  std::filesystem::create_directories(path.parent_path());
  write_file_atomic(path, out);
}

Sections read_checkpoint(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) corrupt(path, "cannot open the checkpoint");
  const std::string data((std::istreambuf_iterator<char>(in)), {});
  if (data.size() < kMagic.size() || data.compare(0, kMagic.size(), kMagic) != 0)
    corrupt(path, "not a rarl checkpoint (its first line is not \"RARL-CHECKPOINT 1\")");
  const size_t eol = data.find('\n', kMagic.size());
  if (eol == std::string::npos) corrupt(path, "the checkpoint is truncated inside its header");
  nlohmann::json header;
  try {
    header = nlohmann::json::parse(data.substr(kMagic.size(), eol - kMagic.size()));
    Sections out;
    size_t pos = eol + 1;
    uint64_t h = fnv1a("");
    for (const auto& s : header.at("sections")) {
      const size_t size = s.at("size").get<size_t>();
      if (pos + size > data.size())
        corrupt(path, fmt::format("the checkpoint is truncated: {} bytes, its header promises {} or more", data.size(), pos + size));
      out.emplace_back(s.at("name").get<std::string>(), data.substr(pos, size));
      h = fnv1a(out.back().second, h);
      pos += size;
    }
    if (pos != data.size()) corrupt(path, "the checkpoint has bytes after its last section");
    if (fmt::format("{:016x}", h) != header.at("fnv1a").get<std::string>())
      corrupt(path, "the checkpoint is corrupt: its checksum does not match its contents");
    return out;
  } catch (const nlohmann::json::exception&) {
    corrupt(path, "the checkpoint header is damaged");
  }
}

const std::string& section(const Sections& sections, const std::string& name, const std::filesystem::path& path) {
  for (const auto& [n, bytes] : sections)
    if (n == name) return bytes;
  corrupt(path, "the checkpoint has no '" + name + "' section");
}

}  // namespace rarl
