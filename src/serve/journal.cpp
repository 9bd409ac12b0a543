#include "serve/journal.hpp"

#include <unistd.h>

#include <stdexcept>

namespace rarl {

Journal::Journal(std::filesystem::path file) : path_(std::move(file)), f_(std::fopen(path_.c_str(), "ab")) {
  if (!f_) throw std::runtime_error("cannot append to " + path_.string());
}

Journal::~Journal() { std::fclose(f_); }

void Journal::append(const Json& entry) {
  const std::string line = entry.dump() + "\n";
  if (std::fwrite(line.data(), 1, line.size(), f_) != line.size() || std::fflush(f_) != 0 || fdatasync(fileno(f_)) != 0)
    throw std::runtime_error("cannot write the journal " + path_.string());
}

}  // namespace rarl
