#include "cli/assembly_rollout.hpp"

#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/assembly_script.hpp"
#include "util/input_error.hpp"

namespace rarl::cli {
namespace {

using Json = nlohmann::ordered_json;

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

int assembly_rollout(const AssemblyTask& task, const std::optional<std::string>& robot,
                     const std::optional<std::string>& human, bool text) {
  if (!robot && !human)
    throw InputError({"rollout", 0, 0}, "no actions given", "expected --robot and --human lists such as --robot start:housing,wait");
  if (text) std::cout << fmt::format(kTextRow, "t", "agent", "action", "event", "K", "D", "reward", "");
  const ScriptResult r = play_script(task, robot, human, [&](const AssemblyStepOutcome& out) {
    for (int i = 0; i < out.count; ++i)
      std::cout << (text ? record_text(task, out.records[i]) : record_json(task, out.records[i]).dump() + "\n");
    std::cout.flush();
  });
  const AssemblyEpisode& e = r.end;
  const int mistakes_used = task.human.mistakes - e.mistakes_left, delay_used = task.human.delay - e.delay_left;
  if (text) {
    std::cout << fmt::format("episode: {} steps, t = {}, {}; mistakes used {}, delay used {}; returns robot {:g} human {:g}\n",
                             e.steps, e.t,
                             e.terminated  ? fmt::format("complete (makespan {})", e.t)
                             : e.truncated ? "truncated at max_time"
                                           : "not finished (script ended)",
                             mistakes_used, delay_used, e.returns[0], e.returns[1]);
    return 0;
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
  std::cout << s.dump() << std::endl;
  return 0;
}

}  // namespace rarl::cli
