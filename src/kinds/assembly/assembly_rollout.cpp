#include "kinds/assembly/assembly_rollout.hpp"

#include <ostream>

#include <fmt/format.h>

#include "core/json.hpp"
#include "kinds/assembly/assembly_script.hpp"
#include "util/input_error.hpp"

namespace rarl {
namespace {

Json record_json(const AssemblyTask& task, const AssemblyRecord& r) {
  Json j;
  j["t"] = r.t;
  j["agent"] = name_of(r.agent);
  j["action"] = token_of(r.action, task);
  j["op"] = r.action.op >= 0 ? Json(task.op(r.action.op).id) : Json(nullptr);
  j["event"] = name_of(r.event);
  if (r.conflict) j["conflict"] = true;
  j["mistakes_left"] = r.mistakes_left;
  j["delay_left"] = r.delay_left;
  j["reward"] = r.reward;
  return j;
}

constexpr const char* kTextRow = "{:>6}  {:<5}  {:<22} {:<10} {:>3} {:>3} {:>7}{}\n";

std::string record_text(const AssemblyTask& task, const AssemblyRecord& r) {
  return fmt::format(kTextRow, r.t, name_of(r.agent), token_of(r.action, task), name_of(r.event), r.mistakes_left,
                     r.delay_left, fmt::format("{:g}", r.reward), r.conflict ? "  (lost to the robot's action)" : "");
}

}  // namespace

void assembly_rollout(const AssemblyTask& task, const RolloutRequest& request, std::ostream& out) {
  if (!request.mode.empty())
    throw InputError({"rollout", 0, 0}, "--mode was given for an assembly task, where both agents always work",
                     "expected no --mode");
  const auto& robot = request.robot;
  const auto& human = request.human;
  const bool text = request.text;
  if (!robot && !human)
    throw InputError({"rollout", 0, 0}, "no actions given", "expected --robot and --human lists such as --robot start:housing,wait");
  if (text) out << fmt::format(kTextRow, "t", "agent", "action", "event", "K", "D", "reward", "");
  const ScriptResult r = play_script(task, robot, human, [&](const AssemblyStepOutcome& o) {
    for (int i = 0; i < o.count; ++i)
      out << (text ? record_text(task, o.records[i]) : record_json(task, o.records[i]).dump() + "\n");
    out.flush();
  });
  const AssemblyEpisode& e = r.end;
  const int mistakes_used = task.human.mistakes - e.mistakes_left, delay_used = task.human.delay - e.delay_left;
  if (text) {
    out << fmt::format("episode: {} steps, t = {}, {}; mistakes used {}, delay used {}; returns robot {:g} human {:g}\n",
                       e.steps, e.t,
                       e.terminated  ? fmt::format("complete (makespan {})", e.t)
                       : e.truncated ? "truncated at max_time"
                                     : "not finished (script ended)",
                       mistakes_used, delay_used, e.returns[0], e.returns[1]);
    return;
  }
  Json s;
  s["summary"] = true;
  s["steps"] = e.steps;
  s["t"] = e.t;
  s["makespan"] = e.terminated ? Json(e.t) : Json(nullptr);
  s["terminated"] = e.terminated;
  s["truncated"] = e.truncated;
  s["mistakes_used"] = mistakes_used;
  s["delay_used"] = delay_used;
  s["returns"] = {{"robot", e.returns[0]}, {"human", e.returns[1]}};
  out << s.dump() << std::endl;
}

}  // namespace rarl
