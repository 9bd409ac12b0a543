#include "core/json.hpp"

#include <fmt/format.h>

namespace rarl {

std::string JsonPath::str() const {
  if (!parent) return key.empty() ? fmt::format("[{}]", index) : std::string(key);
  std::string s = parent->str();
  if (key.empty()) return s + fmt::format("[{}]", index);
  return s.append(".").append(key);
}

void refuse_at(const JsonPath& where, const std::string& what) { throw Refused{400, where.str() + ": " + what}; }

const Json& member_at(const Json& j, const char* key, const JsonPath& where) {
  if (!j.is_object()) refuse_at(where, "expected an object");
  const auto it = j.find(key);
  if (it == j.end()) refuse_at(where, fmt::format("expected \"{}\"", key));
  return *it;
}

const std::string& string_at(const Json& j, const char* key, const JsonPath& where) {
  const Json& v = member_at(j, key, where);
  if (!v.is_string()) refuse_at(where / key, "expected a string");
  return v.get_ref<const std::string&>();
}

int int_at(const Json& j, const char* key, int low, int high, const JsonPath& where) {
  const Json& v = member_at(j, key, where);
  if (!v.is_number_integer()) refuse_at(where / key, "expected an integer");
  const auto x = v.get<int64_t>();
  if (v.is_number_unsigned() ? v.get<uint64_t>() > static_cast<uint64_t>(high) : (x < low || x > high))
    refuse_at(where / key, fmt::format("expected {} to {}", low, high));
  return static_cast<int>(x);
}

void check_state_kind(const Json& state, std::string_view kind, const JsonPath& where) {
  if (!state.is_object()) refuse_at(where, "expected a state object");
  if (const auto it = state.find("kind"); it != state.end() && (!it->is_string() || it->get_ref<const std::string&>() != kind))
    refuse_at(where / "kind", fmt::format("this policy plays {} states", kind));
}

}  // namespace rarl
