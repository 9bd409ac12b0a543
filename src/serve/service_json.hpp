#pragma once
// What every part of the decision service shares: its JSON type, and the exception that turns
// into a JSON error reply with a status (400, 404, 409, ...).
#include <string>

#include <nlohmann/json.hpp>

namespace rarl {

using Json = nlohmann::ordered_json;  // keys stay in the order written: replies read top to bottom

struct Refused {
  int status;
  std::string message;
};

}  // namespace rarl
