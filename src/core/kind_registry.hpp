#pragma once
// Every kind of task rarl knows, keyed by the name a task file gives in `kind:` (OpenSpiel's
// game registry is the model). A kind registers itself with a KindRegisterer in its own folder;
// the rarl_kinds object library links every registered kind into each program, so nothing
// outside the kinds names one. A file that gives no `kind:` is a grid: the paper's format came
// first, and its files say nothing of kinds.
#include <span>
#include <string>
#include <string_view>

#include "util/input_error.hpp"

namespace YAML {
class Node;
}

namespace rarl {

class Kind;

struct KindRegisterer {
  explicit KindRegisterer(const Kind& kind);
};

inline constexpr std::string_view kUnnamedKind = "grid";  // the kind of a file without `kind:`

// The registered kinds: the unnamed kind first, then by name.
std::span<const Kind* const> registered_kinds();
// Null when no kind has that name.
const Kind* find_kind(std::string_view name);
// An InputError at `where` naming the kinds there are (and the nearest) when none has the name.
const Kind& kind_named(std::string_view name, const Location& where);
// The kind a task file declares in its YAML `document` (null: the file is not YAML). A file that
// is not YAML or not a mapping goes to the unnamed kind, whose loader reports the problem with its
// location.
const Kind& declared_kind(const YAML::Node* document, const std::string& source);
// "grid or assembly", for messages and help texts.
std::string kind_names();

}  // namespace rarl
