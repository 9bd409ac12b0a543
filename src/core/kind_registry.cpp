#include "core/kind_registry.hpp"

#include <algorithm>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/kind.hpp"
#include "util/suggest.hpp"

namespace rarl {
namespace {

// Filled by the registerers before main (a function-local static: safe whatever order the
// kinds' files are initialised in), kept in one order whatever that order was: the unnamed kind
// first (the paper's grid: listings have always begun with it), then by name.
std::vector<const Kind*>& registry() {
  static std::vector<const Kind*> kinds;
  return kinds;
}

std::vector<std::string> names() {
  std::vector<std::string> out;
  for (const Kind* k : registry()) out.emplace_back(k->name());
  return out;
}

}  // namespace

KindRegisterer::KindRegisterer(const Kind& kind) {
  auto& kinds = registry();
  const auto key = [](const Kind* k) { return std::pair(k->name() != kUnnamedKind, k->name()); };
  kinds.insert(std::upper_bound(kinds.begin(), kinds.end(), &kind, [&](const Kind* a, const Kind* b) { return key(a) < key(b); }),
               &kind);
}

std::span<const Kind* const> registered_kinds() { return registry(); }

const Kind* find_kind(std::string_view name) {
  for (const Kind* k : registry())
    if (k->name() == name) return k;
  return nullptr;
}

std::string kind_names() { return join_alternatives(names()); }

const Kind& kind_named(std::string_view name, const Location& where) {
  if (const Kind* k = find_kind(name)) return *k;
  std::string problem = "kind is '" + std::string(name) + "'";
  if (auto near = nearest(name, names())) problem += "; did you mean '" + *near + "'?";
  throw InputError(where, problem, "expected " + kind_names());
}

const Kind& declared_kind(const YAML::Node* document, const std::string& source) {
  const Kind& unnamed = kind_named(kUnnamedKind, {source, 0, 0});
  if (!document || !document->IsMap()) return unnamed;
  const YAML::Node kind = (*document)["kind"];
  if (!kind.IsDefined()) return unnamed;
  const Location where{source, kind.Mark().line + 1, kind.Mark().column + 1};
  if (!kind.IsScalar()) throw InputError(where, "kind is not a name", "expected " + kind_names());
  if (kind.Tag() == "!")  // as every plain value of a task file, the name is written without quotes
    throw InputError(where, "kind is the quoted text \"" + kind.Scalar() + "\"", "expected " + kind_names() + " written without quotes");
  return kind_named(kind.Scalar(), where);
}

}  // namespace rarl
