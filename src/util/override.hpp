#pragma once
// One `--set KEY=VALUE` from the command line, e.g. {"rules.explored_by", "any"}. The value is
// read as YAML, so `--set rewards.idle={robot: -5, human: -5}` works too.
#include <string>
#include <string_view>

namespace rarl {

struct Override {
  std::string key;
  std::string value;
  std::string label() const { return "--set " + key + "=" + value; }
};

// Splits "KEY=VALUE"; an argument without '=' is an InputError.
Override parse_override(std::string_view argument);

}  // namespace rarl
