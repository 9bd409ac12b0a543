#include "kinds/assembly/assembly_action.hpp"

#include "util/input_error.hpp"
#include "util/suggest.hpp"

namespace rarl {

std::string_view name_of(Verb v) {
  switch (v) {
    case Verb::wait: return "wait";
    case Verb::start: return "start";
    case Verb::rework: return "rework";
    case Verb::hold: return "hold";
    case Verb::await: return "await";
  }
  return "?";
}

std::string token_of(AssemblyAction a, const AssemblyTask& task) {
  if (a.verb == Verb::wait || a.verb == Verb::await) return std::string(name_of(a.verb));
  return std::string(name_of(a.verb)) + ":" + task.op(a.op).id;
}

std::vector<ScriptedAction> parse_assembly_actions(std::string_view text, const AssemblyTask& task,
                                                   std::string_view source) {
  std::vector<ScriptedAction> out;
  std::vector<std::string> ids;
  for (const auto& op : task.operations) ids.push_back(op.id);
  static const std::vector<std::string> verbs = {"start", "rework", "hold", "wait", "await"};
  size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ',' || text[i] == ' ' || text[i] == '\t')) ++i;
    if (i == text.size()) break;
    const size_t begin = i;
    while (i < text.size() && text[i] != ',' && text[i] != ' ' && text[i] != '\t') ++i;
    const std::string token(text.substr(begin, i - begin));
    const Location at{std::string(source), 1, static_cast<int>(begin + 1)};
    const size_t colon = token.find(':');
    const std::string verb = token.substr(0, colon);
    ScriptedAction s{{}, static_cast<int>(begin + 1)};
    if ((verb == "wait" || verb == "await") && colon == std::string::npos) {
      if (verb == "await") s.action.verb = Verb::await;
      out.push_back(s);
      continue;
    }
    if (verb == "start") s.action.verb = Verb::start;
    else if (verb == "rework") s.action.verb = Verb::rework;
    else if (verb == "hold") s.action.verb = Verb::hold;
    else {
      std::string problem = "'" + token + "' is not an action";
      if (auto near = nearest(verb, verbs)) problem += "; did you mean '" + *near + "'?";
      throw InputError(at, problem, "expected start:ID, rework:ID, hold:ID, wait or await, separated by commas");
    }
    if (colon == std::string::npos || colon + 1 == token.size())
      throw InputError(at, "'" + token + "' names no operation", "expected " + verb + ":ID, such as " + verb + ":" + task.op(0).id);
    const std::string id = token.substr(colon + 1);
    s.action.op = task.find(id);
    if (s.action.op < 0) {
      std::string problem = "'" + token + "': '" + id + "' is not an operation of task '" + task.name + "'";
      if (auto near = nearest(id, ids)) problem += "; did you mean '" + *near + "'?";
      throw InputError(at, problem, "expected one of the task's operation ids");
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace rarl
