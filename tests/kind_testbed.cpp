#include "kind_testbed.hpp"

#include <utility>

namespace rarl::testing {
namespace {

using Testbeds = std::vector<std::pair<std::string, std::function<std::vector<ConformanceCase>()>>>;

Testbeds& testbeds() {
  static Testbeds all;
  return all;
}

}  // namespace

TestbedRegisterer::TestbedRegisterer(std::string kind, std::function<std::vector<ConformanceCase>()> cases) {
  testbeds().emplace_back(std::move(kind), std::move(cases));
}

std::vector<std::string> kinds_with_testbeds() {
  std::vector<std::string> out;
  for (const auto& [kind, cases] : testbeds()) out.push_back(kind);
  return out;
}

std::vector<ConformanceCase> conformance_cases() {
  std::vector<ConformanceCase> out;
  for (const auto& [kind, cases] : testbeds())
    for (ConformanceCase& c : cases()) out.push_back(std::move(c));
  return out;
}

}  // namespace rarl::testing
