#include "kinds/assembly/assembly_values_text.hpp"

#include <fmt/format.h>

namespace rarl {

Json value_json(const std::optional<int>& v) { return v ? Json(*v) : Json(nullptr); }

Json bounds_json(const ValueBounds& v) {
  return {{"lower", v.lower}, {"upper", value_json(v.upper)}, {"exact", v.exact()}, {"method", v.method},
          {"states", v.states}, {"seconds", v.seconds}};
}

// A schedule's waits are the human's dawdling on its delay budget (the others are not kept).
static std::string_view work_name(Work w) { return w == Work::wait ? "delay" : name_of(w); }

Json schedule_json(const AssemblyTask& t, const Schedule& s) {
  Json list = Json::array();
  for (const auto& w : s.work)
    list.push_back({{"agent", name_of(w.agent)},
                    {"work", work_name(w.work)},
                    {"op", w.op >= 0 ? Json(t.op(w.op).id) : Json(nullptr)},
                    {"start", w.start},
                    {"end", w.end >= 0 ? Json(w.end) : Json(nullptr)}});
  return list;
}

std::string schedule_text(const AssemblyTask& t, const Schedule& s) {
  std::string out;
  for (const auto& w : s.work) {
    const std::string_view what = work_name(w.work);
    std::string line = fmt::format("  {:>6} {:>6}  {:<5}  {:<7} {}", w.start, w.end >= 0 ? std::to_string(w.end) : "-",
                                   name_of(w.agent), what, w.op >= 0 ? t.op(w.op).id : "");
    while (line.back() == ' ') line.pop_back();
    out += line + "\n";
  }
  return out;
}

Json values_json(const AssemblyTask& t, const AssemblyValues& v) {
  Json j;
  j["task"] = t.name;
  j["budget"] = {{"mistakes", v.budget.mistakes}, {"delay", v.budget.delay}};
  j["nominal"] = value_json(v.nominal.value);
  j["robust"] = value_json(v.robust.value);
  j["exact"] = v.exact();
  j["states"] = v.nominal.states + v.robust.states;
  j["seconds"] = v.seconds;
  j["bounds"] = {{"nominal", bounds_json(v.nominal)}, {"robust", bounds_json(v.robust)}};
  Json baselines = Json::object();
  for (const auto& b : v.baselines)
    baselines[b.name] = {{"nominal", b.nominal}, {"worst", value_json(b.worst)}, {"worst_at_most", value_json(b.worst ? b.worst : b.worst_upper)}};
  j["baselines"] = baselines;
  j["robust_robot"] = {{"nominal", value_json(v.robust_cooperative)}, {"worst", value_json(v.robust.value)}};
  j["robust_fast_robot"] = {{"nominal", value_json(v.fastest_cooperative)}, {"worst", value_json(v.robust.value)}};
  j["max_time"] = t.rules.max_time;
  return j;
}

std::string values_text(const AssemblyTask& t, const AssemblyValues& v, const std::vector<RobotRow>& extra) {
  const int K = v.budget.mistakes, D = v.budget.delay;
  std::string out = fmt::format("{}: {} operations, {} turns, {}; human budget K = {}, D = {}\n\n", t.name, t.size(),
                                name_of(t.rules.turns), t.rules.robot_hold ? "the robot may hold" : "no holds", K, D);
  auto line = [](const char* what, const std::string& symbol, const ValueBounds& b) {
    return fmt::format("{:<17} {:<12} = {:<16} {}{} ({}, {:.3f} s)\n", what, symbol, value_text(b), b.exact() ? "exact" : "BOUNDS",
                       b.states ? fmt::format(", {} states", b.states) : "", b.method, b.seconds);
  };
  out += line("nominal makespan", "T_nom", v.nominal);
  out += line("robust makespan", fmt::format("T_rob({}, {})", K, D), v.robust);
  if (v.exact())
    out += fmt::format("  the price of robustness: +{} time units (+{:.0f}%)\n", *v.robust.value - *v.nominal.value,
                       100.0 * (*v.robust.value - *v.nominal.value) / *v.nominal.value);
  out += fmt::format("\n{:<16} {:>8}  {:>12}\n", "robot", "nominal", fmt::format("worst ({}, {})", K, D));
  for (const auto& b : v.baselines)
    out += fmt::format("  {:<14} {:>8}  {:>12}\n", b.name, b.nominal,
                       b.worst         ? std::to_string(*b.worst)
                       : b.worst_upper ? fmt::format("<= {} (bound)", *b.worst_upper)
                                       : "? (too many states)");
  if (v.robust_cooperative)
    out += fmt::format("  {:<14} {:>8}  {:>12}\n", "robust (exact)", *v.robust_cooperative, *v.robust.value);
  if (v.fastest_cooperative)
    out += fmt::format("  {:<14} {:>8}  {:>12}\n", "robust, fast", *v.fastest_cooperative, *v.robust.value);
  for (const auto& r : extra) out += fmt::format("  {:<14} {:>8}  {:>12}\n", r.name, r.nominal, r.worst);
  out += "(nominal: with the cooperative human, who takes the open operation of longest remaining path and never\n"
         " dawdles; worst: against the worst human within the budgets)\n";
  const int biggest = v.robust.upper.value_or(v.nominal.upper.value_or(0));
  if (biggest > t.rules.max_time)
    out += fmt::format("note: values above rules.max_time = {} would be cut off in an episode\n", t.rules.max_time);
  return out;
}

}  // namespace rarl
