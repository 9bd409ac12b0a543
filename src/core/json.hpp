#pragma once
// The JSON every part shares (metrics lines, service payloads, episode states), the refusal that
// becomes a JSON error reply with its status (400, 404, 409, ...), and the located reading of
// request values: an error names where the value sits ("states[3].agents.human.work").
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace rarl {

using Json = nlohmann::ordered_json;  // keys stay in the order written: replies read top to bottom

struct Refused {
  int status;
  std::string message;
};

// Where a value sits in a request, spelled out only when something there is wrong: reading the
// thousands of fields of a large /v1/decide formats none. A path refers to its parent: make a
// child for a call, or of a path that outlives it.
struct JsonPath {
  const JsonPath* parent = nullptr;
  std::string_view key;  // a member's name; empty for an array element
  size_t index = 0;      // the element's index, when `key` is empty

  JsonPath operator/(std::string_view member) const { return {this, member}; }
  JsonPath operator[](size_t element) const { return {this, {}, element}; }
  std::string str() const;
};

// Refused (400) "WHERE: WHAT".
[[noreturn]] void refuse_at(const JsonPath& where, const std::string& what);
// The member `key` of the object `j` at `where` (refused when `j` is no object or lacks it).
const Json& member_at(const Json& j, const char* key, const JsonPath& where);
const std::string& string_at(const Json& j, const char* key, const JsonPath& where);
// An integer within [low, high]; doubles and huge numbers are refused, not rounded.
int int_at(const Json& j, const char* key, int low, int high, const JsonPath& where);
// A state object whose "kind", when given, is `kind`.
void check_state_kind(const Json& state, std::string_view kind, const JsonPath& where);

}  // namespace rarl
