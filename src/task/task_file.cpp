#include "task/task_file.hpp"

#include <yaml-cpp/yaml.h>

#include "task/assembly_loader.hpp"
#include "task/task_loader.hpp"
#include "util/input_error.hpp"
#include "util/suggest.hpp"
#include "util/text_file.hpp"

namespace rarl {

std::string_view name_of(TaskKind k) { return k == TaskKind::grid ? "grid" : "assembly"; }

TaskKind declared_kind(std::string_view text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception&) {
    return TaskKind::grid;  // the loader reports the syntax error with its location
  }
  if (!root.IsMap()) return TaskKind::grid;
  const YAML::Node kind = root["kind"];
  if (!kind.IsDefined()) return TaskKind::grid;
  if (kind.IsScalar() && kind.Tag() != "!" && kind.Scalar() == "assembly") return TaskKind::assembly;
  if (kind.IsScalar() && kind.Tag() != "!" && kind.Scalar() == "grid") return TaskKind::grid;
  std::string problem = "kind is " + (kind.IsScalar() ? "'" + kind.Scalar() + "'" : std::string("not a name"));
  static const std::vector<std::string> kinds = {"grid", "assembly"};
  if (kind.IsScalar())
    if (auto near = nearest(kind.Scalar(), kinds)) problem += "; did you mean '" + *near + "'?";
  throw InputError({source, kind.Mark().line + 1, kind.Mark().column + 1}, problem, "expected grid or assembly");
}

AnyTask load_any_task_text(std::string_view text, const std::string& source, std::span<const Override> overrides) {
  for (const auto& o : overrides)
    if (o.key == "kind")
      throw InputError({o.label(), 0, 0}, "the kind of a task cannot be set", "expected a task file of the kind wanted");
  check_text(text, source);
  if (declared_kind(text, source) == TaskKind::assembly) return load_assembly_text(text, source, overrides);
  return load_task_text(text, source, overrides);
}

AnyTask load_any_task_file(const std::string& path, std::span<const Override> overrides) {
  return load_any_task_text(read_text_file(path, "task"), path, overrides);
}

std::string to_yaml(const AnyTask& task) {
  return std::visit([](const auto& t) { return to_yaml(t); }, task);
}

}  // namespace rarl
