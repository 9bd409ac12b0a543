#include "util/yaml_reader.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <set>
#include <sstream>

namespace rarl {

const YAML::Node kUndefined(YAML::NodeType::Undefined);

Override parse_override(std::string_view argument) {
  const auto eq = argument.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw InputError({"--set " + std::string(argument), 0, 0}, "the setting has no '='",
                     "expected --set KEY=VALUE, such as --set rules.turns=simultaneous");
  return {std::string(argument.substr(0, eq)), std::string(argument.substr(eq + 1))};
}

std::vector<std::string> child_keys(std::span<const std::string> keys, std::string_view parent) {
  std::vector<std::string> out;
  for (const auto& k : keys) {
    std::string_view key = k;
    if (parent.empty()) {
      if (key.find_first_of(".[") == std::string_view::npos) out.emplace_back(key);
    } else if (key.size() > parent.size() + 1 && key.substr(0, parent.size()) == parent &&
               key[parent.size()] == '.') {
      std::string_view rest = key.substr(parent.size() + 1);
      if (rest.find_first_of(".[") == std::string_view::npos) out.emplace_back(rest);
    }
  }
  return out;
}

std::string schema_path(std::string_view path) {
  std::string out;
  for (size_t i = 0; i < path.size(); ++i) {
    if (path[i] == '[') {
      out += "[]";
      i = path.find(']', i);
      if (i == std::string_view::npos) break;
    } else {
      out += path[i];
    }
  }
  return out;
}

std::string join_path(std::string_view parent, std::string_view key) {
  return parent.empty() ? std::string(key) : std::string(parent) + "." + std::string(key);
}

std::string item_path(std::string_view list, size_t i) {
  return std::string(list) + "[" + std::to_string(i + 1) + "]";
}

std::string yaml_quoted(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string describe_type(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "empty";
    case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    default: return "missing";
  }
}

namespace {

// Where each document of a stream starts (its first node), and nothing else.
struct DocumentStarts final : YAML::EventHandler {
  std::vector<YAML::Mark> marks;
  bool open = false;  // a document started and its first node is not seen yet
  void node(const YAML::Mark& m) {
    if (open) marks.push_back(m), open = false;
  }
  void OnDocumentStart(const YAML::Mark&) override { open = true; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t, const std::string&) override { node(m); }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override { node(m); }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override { node(m); }
  void OnMapEnd() override {}
};

}  // namespace

YAML::Node parse_yaml_mapping(std::string_view text, const std::string& source, const YamlSchema& schema,
                              const YAML::Node* loaded) {
  std::vector<YAML::Node> docs;
  const std::string example =
      "expected a " + schema.kind + ": a mapping with keys " + join_alternatives(child_keys(schema.keys, ""));
  const std::string whole(text);
  DocumentStarts starts;
  try {
    // Documents are counted by the parser rather than with YAML::LoadAll: on some malformed
    // input (a stray ',') yaml-cpp 0.7 finds empty documents at the same place for ever (its
    // issue #1040), and LoadAll keeps them until memory runs out. A document that does not move
    // past the one before is that, and ends the count.
    std::istringstream in(whole);
    YAML::Parser parser(in);
    while (parser.HandleNextDocument(starts) &&
           !(starts.marks.size() > 1 && starts.marks.back().pos <= starts.marks[starts.marks.size() - 2].pos)) {
    }
    if (starts.marks.size() == 1) docs.push_back(loaded ? *loaded : YAML::Load(whole));
  } catch (const YAML::DeepRecursion& e) {
    throw InputError({source, e.mark.line + 1, e.mark.column + 1}, "the YAML is nested too deeply",
                     "expected a " + schema.kind + " file of a few levels");
  } catch (const YAML::Exception& e) {
    const Location at = e.mark.is_null() ? Location{source, 0, 0} : Location{source, e.mark.line + 1, e.mark.column + 1};
    throw InputError(at, "YAML syntax error: " + e.msg, "expected valid YAML");
  }
  if (starts.marks.size() > 1) {
    const YAML::Mark m = starts.marks[1];
    if (m.pos <= starts.marks[0].pos)  // the bug above: a token no document can start with
      throw InputError({source, m.line + 1, m.column + 1},
                       m.pos >= 0 && static_cast<size_t>(m.pos) < whole.size() && std::isprint(static_cast<unsigned char>(whole[m.pos]))
                           ? std::string("YAML syntax error: unexpected '") + whole[m.pos] + "'"
                           : std::string("YAML syntax error: unexpected text"),
                       "expected valid YAML");
    throw InputError({source, m.line >= 0 ? m.line + 1 : 0, 0},
                     "the file holds " + std::to_string(starts.marks.size()) + " YAML documents",
                     "expected one " + schema.kind + " per file");
  }
  if (docs.empty() || docs[0].IsNull())
    throw InputError({source, 0, 0}, "the file has no content, only comments or blank lines", example);
  if (!docs[0].IsMap())
    throw InputError({source, docs[0].Mark().line + 1, docs[0].Mark().column + 1},
                     "the top level is " + describe_type(docs[0]), example);
  return docs[0];
}

// yaml-cpp's Node::operator= rebinds the referenced data, so walk down by recursion with fresh
// Node handles instead of reassigning one.
static void set_at(YAML::Node node, std::span<const std::string> parts, const YAML::Node& value) {
  if (parts.size() == 1) {
    node[parts[0]] = value;
    return;
  }
  YAML::Node child = node[parts[0]];
  // A parent that is not a mapping is the file's own error; the parser reports it there.
  if (child.IsDefined() && !child.IsMap() && !child.IsNull()) return;
  set_at(child, parts.subspan(1), value);
}

void apply_overrides(YAML::Node& root, std::span<const Override> overrides, const YamlSchema& schema) {
  std::vector<std::string> settable;
  for (const auto& k : schema.keys)
    if (k.find('[') == std::string::npos) settable.push_back(k);
  for (const auto& o : overrides) {
    const Location at{o.label(), 0, 0};
    if (std::find(settable.begin(), settable.end(), o.key) == settable.end()) {
      std::string problem = "unknown " + schema.kind + " key '" + o.key + "'";
      if (auto near = nearest(o.key, settable)) problem += "; did you mean '" + *near + "'?";
      throw InputError(at, problem, "expected a key such as " + schema.example_keys);
    }
    YAML::Node value;
    try {
      value = YAML::Load(o.value);
    } catch (const YAML::Exception& e) {
      throw InputError(at, "the value is not valid YAML: " + e.msg, "expected a number, a name or {robot: X, human: Y}");
    }
    std::vector<std::string> parts;
    for (size_t begin = 0;;) {
      const size_t dot = o.key.find('.', begin);
      parts.push_back(o.key.substr(begin, dot == std::string::npos ? std::string::npos : dot - begin));
      if (dot == std::string::npos) break;
      begin = dot + 1;
    }
    set_at(root, parts, value);
  }
}

YamlReader::YamlReader(std::string source, std::span<const Override> overrides, const YamlSchema& schema)
    : source_(std::move(source)), schema_(schema) {
  for (const auto& o : overrides) overridden_[o.key] = o.label();
}

Location YamlReader::where(const YAML::Node& n, std::string_view path) const {
  // A value that came from --set has no place in the file: name the argument instead.
  std::string p(path);
  while (!p.empty()) {
    if (auto it = overridden_.find(p); it != overridden_.end()) return {it->second, 0, 0};
    const auto cut = p.find_last_of(".[");
    p = cut == std::string::npos ? std::string() : p.substr(0, cut);
  }
  const YAML::Mark m = n.Mark();
  if (m.is_null() || m.line < 0) return {source_, 0, 0};
  return {source_, m.line + 1, m.column + 1};
}

void YamlReader::fail(const YAML::Node& n, std::string_view path, std::string problem, std::string expected) const {
  throw InputError(where(n, path), std::move(problem), std::move(expected));
}

void YamlReader::expect_map(const YAML::Node& n, std::string_view path) const {
  if (!n.IsMap())
    fail(n, path, std::string(path) + " is " + describe_type(n),
         "expected a mapping with keys " + join_alternatives(child_keys(schema_.keys, schema_path(path)), " and "));
  check_keys(n, path);
}

void YamlReader::expect_list(const YAML::Node& n, std::string_view path, std::string_view of_what) const {
  if (!n.IsSequence())
    fail(n, path, std::string(path) + " is " + describe_type(n), "expected a list of " + std::string(of_what));
}

void YamlReader::check_keys(const YAML::Node& map, std::string_view path) const {
  const std::vector<std::string> allowed = child_keys(schema_.keys, schema_path(path));
  std::set<std::string> seen;
  for (auto it = map.begin(); it != map.end(); ++it) {
    const YAML::Node key = it->first;  // a copy: it->first lives in a temporary proxy
    if (!key.IsScalar())
      fail(key, path, "a key of " + (path.empty() ? std::string("the top level") : std::string(path)) + " is not a plain name",
           "expected one of " + join_alternatives(allowed));
    const std::string& k = key.Scalar();
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
      std::string problem = "unknown key '" + k + "'" + (path.empty() ? "" : " in " + std::string(path));
      if (auto near = nearest(k, allowed)) problem += "; did you mean '" + *near + "'?";
      fail(key, join_path(path, k), problem, "expected one of " + join_alternatives(allowed));
    }
    if (!seen.insert(k).second)
      fail(key, join_path(path, k), "duplicate key '" + join_path(path, k) + "'", "expected each key once");
  }
}

std::string YamlReader::text(const YAML::Node& n, std::string_view path) const {
  if (!n.IsScalar()) fail(n, path, std::string(path) + " is " + describe_type(n), "expected text");
  return n.Scalar();
}

static std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

double YamlReader::number(const YAML::Node& n, std::string_view path) const {
  const std::string s = plain_scalar(n, path, "a number");
  double v = 0;
  const char* first = s.data() + (s.starts_with('+') ? 1 : 0);
  const auto [end, ec] = std::from_chars(first, s.data() + s.size(), v);
  const std::string l = lower(s);
  if (l == ".inf" || l == "-.inf" || l == "+.inf" || l == ".nan" ||
      (ec == std::errc() && end == s.data() + s.size() && !std::isfinite(v)) || ec == std::errc::result_out_of_range)
    fail(n, path, std::string(path) + " is " + s + ", not a finite number", "expected a finite number");
  if (ec != std::errc() || end != s.data() + s.size()) fail(n, path, std::string(path) + " is '" + s + "'", "expected a number");
  return v;
}

long long YamlReader::integer(const YAML::Node& n, std::string_view path, long long lo, long long hi,
                              std::string_view range_text) const {
  const std::string s = plain_scalar(n, path, "an integer");
  long long v = 0;
  const char* first = s.data() + (s.starts_with('+') ? 1 : 0);
  const auto [end, ec] = std::from_chars(first, s.data() + s.size(), v);
  if (ec == std::errc::result_out_of_range || (ec == std::errc() && end == s.data() + s.size() && (v < lo || v > hi)))
    fail(n, path, std::string(path) + " is " + s + ", out of range", "expected " + std::string(range_text));
  if (ec != std::errc() || end != s.data() + s.size())
    fail(n, path, std::string(path) + " is '" + s + "'", "expected " + std::string(range_text));
  return v;
}

bool YamlReader::boolean(const YAML::Node& n, std::string_view path) const {
  const std::string s = lower(plain_scalar(n, path, "true or false"));
  if (s == "true") return true;
  if (s == "false") return false;
  fail(n, path, std::string(path) + " is '" + n.Scalar() + "'", "expected true or false");
}

std::string YamlReader::plain_scalar(const YAML::Node& n, std::string_view path, std::string_view kind) const {
  if (!n.IsScalar()) fail(n, path, std::string(path) + " is " + describe_type(n), "expected " + std::string(kind));
  if (n.Tag() == "!")
    fail(n, path, std::string(path) + " is the quoted text \"" + n.Scalar() + "\"",
         "expected " + std::string(kind) + " written without quotes");
  return n.Scalar();
}

}  // namespace rarl
