#pragma once
// Strict, located reading of the project's YAML files (tasks, training configs). A file's keys
// are described by a table of dotted paths ("rules.max_steps", list items as "terminals[]");
// the same table checks file keys and `--set` keys, and offers "did you mean" for both.
#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "util/input_error.hpp"
#include "util/override.hpp"
#include "util/suggest.hpp"

namespace rarl {

// What a kind of file is and which keys it holds; `kind` names it in messages ("task").
struct YamlSchema {
  std::string kind;
  std::span<const std::string> keys;
  std::string example_keys;  // for --set messages: "rules.turns or rewards.collision.robot"
};

// The keys directly below `parent` ("" for the top level, "terminals[]" for a list item).
std::vector<std::string> child_keys(std::span<const std::string> keys, std::string_view parent);
// "terminals[3].state" -> "terminals[].state", the form the key table uses.
std::string schema_path(std::string_view path);
std::string join_path(std::string_view parent, std::string_view key);
std::string item_path(std::string_view list, size_t i);  // 1-based: "terminals[1]"
std::string describe_type(const YAML::Node& n);

// `s` as a double-quoted YAML scalar, for the files the program writes.
std::string yaml_quoted(std::string_view s);

// YAML::Node() is a defined null node; an absent value must be an undefined one.
extern const YAML::Node kUndefined;

// Parses one YAML document whose top level is a mapping; every failure is a located error.
// `loaded`: the text's first document as YAML::Load gives it, when the caller has loaded it
// already (a task file's kind is read from it first): it is then not loaded again.
YAML::Node parse_yaml_mapping(std::string_view text, const std::string& source, const YamlSchema& schema,
                              const YAML::Node* loaded = nullptr);

// Puts each --set value into the tree at its path, after checking the path is a settable key.
void apply_overrides(YAML::Node& root, std::span<const Override> overrides, const YamlSchema& schema);

// Reads typed values from the YAML tree, turning every problem into a located InputError.
class YamlReader {
 public:
  YamlReader(std::string source, std::span<const Override> overrides, const YamlSchema& schema);

  const std::string& source() const { return source_; }
  Location where(const YAML::Node& n, std::string_view path) const;
  [[noreturn]] void fail(const YAML::Node& n, std::string_view path, std::string problem,
                         std::string expected = {}) const;

  void expect_map(const YAML::Node& n, std::string_view path) const;  // and check its keys
  void expect_list(const YAML::Node& n, std::string_view path, std::string_view of_what) const;
  void check_keys(const YAML::Node& map, std::string_view path) const;

  std::string text(const YAML::Node& n, std::string_view path) const;
  double number(const YAML::Node& n, std::string_view path) const;
  long long integer(const YAML::Node& n, std::string_view path, long long lo, long long hi,
                    std::string_view range_text) const;
  bool boolean(const YAML::Node& n, std::string_view path) const;

  template <class E>
  E choice(const YAML::Node& n, std::string_view path, std::initializer_list<std::pair<const char*, E>> options) const {
    std::vector<std::string> names;
    for (const auto& [name, value] : options) names.emplace_back(name);
    for (const auto& [name, value] : options)
      if (n.IsScalar() && n.Scalar() == name) return value;
    std::string problem = std::string(path) + " is " + describe_type(n);
    if (n.IsScalar())
      if (auto near = nearest(n.Scalar(), names)) problem += "; did you mean '" + *near + "'?";
    fail(n, path, problem, "expected " + join_alternatives(names));
  }

 private:
  // Strictness of the format: a number must be written as a number, not as "-10".
  std::string plain_scalar(const YAML::Node& n, std::string_view path, std::string_view kind) const;

  std::string source_;
  std::map<std::string, std::string> overridden_;
  YamlSchema schema_;
};

}  // namespace rarl
