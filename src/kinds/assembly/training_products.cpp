#include "kinds/assembly/training_products.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <filesystem>

#include "core/task_file.hpp"
#include "kinds/assembly/product_import.hpp"
#include "util/input_error.hpp"
#include "util/text_file.hpp"
#include "util/random.hpp"

namespace rarl {
namespace {

namespace fs = std::filesystem;

constexpr const char* kSpecHint =
    "expected ops=A..B,order-strength=X..Y[,count=N][,min-time=T][,max-time=T], e.g. ops=10..40,order-strength=0.2..0.6";

// The next comma-separated item of `rest`, which loses it and its comma.
std::string_view next_item(std::string_view& rest) {
  const size_t comma = rest.find(',');
  const std::string_view item = rest.substr(0, comma);
  rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
  return item;
}

[[noreturn]] void bad_spec(const std::string& what) { throw InputError({"train.generate", 0, 0}, what, kSpecHint); }

template <class T>
T number(std::string_view text, std::string_view key) {
  T v{};
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc{} || end != text.data() + text.size()) bad_spec(fmt::format("{}={} is not a number", key, text));
  return v;
}

template <class T>
std::pair<T, T> range(std::string_view text, std::string_view key) {
  const size_t dots = text.find("..");
  if (dots == std::string_view::npos) {
    const T v = number<T>(text, key);
    return {v, v};
  }
  const T lo = number<T>(text.substr(0, dots), key), hi = number<T>(text.substr(dots + 2), key);
  if (hi < lo) bad_spec(fmt::format("{}={} runs backwards", key, text));
  return {lo, hi};
}

}  // namespace

GenerateSpec parse_generate_spec(std::string_view text) {
  GenerateSpec g;
  bool ops = false, strength = false;
  while (!text.empty()) {
    const std::string_view item = next_item(text);
    const size_t eq = item.find('=');
    if (eq == std::string_view::npos) bad_spec(fmt::format("'{}' has no '='", item));
    const std::string_view key = item.substr(0, eq), value = item.substr(eq + 1);
    if (key == "ops") std::tie(g.ops_low, g.ops_high) = range<int>(value, key), ops = true;
    else if (key == "order-strength") std::tie(g.strength_low, g.strength_high) = range<double>(value, key), strength = true;
    else if (key == "count") g.count = number<int>(value, key);
    else if (key == "min-time") g.min_time = number<int>(value, key);
    else if (key == "max-time") g.max_time = number<int>(value, key);
    else bad_spec(fmt::format("unknown key '{}'", key));
  }
  if (!ops || !strength) bad_spec("needs both ops and order-strength");
  if (g.ops_low < 1 || g.ops_high > kMaxOperations) bad_spec(fmt::format("ops must lie in 1..{}", kMaxOperations));
  if (g.strength_low < 0 || g.strength_high > 1) bad_spec("order-strength must lie in 0..1");
  if (g.count < 1 || g.count > 100000) bad_spec("count must lie in 1..100000");
  if (g.min_time < 1 || g.max_time < g.min_time || g.max_time > kMaxDuration) bad_spec("times must be 1 <= min-time <= max-time");
  return g;
}

std::vector<std::string> training_humans(const TrainConfig& c) {
  std::vector<std::string> out;
  std::string_view list = c.human;
  do {
    const std::string item(next_item(list));
    if (item.empty())
      throw InputError({"train.human", 0, 0}, fmt::format("'{}' has an empty item", c.human),
                       "one human, or several separated by commas, e.g. worst-case,sloppy:0.3");
    if (std::find(out.begin(), out.end(), item) != out.end())
      throw InputError({"train.human", 0, 0}, fmt::format("'{}' names {} twice", c.human, item),
                       "each human once; the humans are drawn with equal chances");
    out.push_back(item);
  } while (!list.empty());
  return out;
}

std::vector<AssemblyTask> training_products(const AssemblyTask& task, const TrainConfig& c) {
  std::vector<AssemblyTask> out = {task};
  // Each listed entry: a task file, or a folder whose .yaml files are tasks (in name order).
  std::string_view list = c.products;
  while (!list.empty()) {
    const std::string entry(next_item(list));
    if (entry.empty()) continue;
    const std::vector<std::string> files = fs::is_directory(entry) ? yaml_files_in(entry) : std::vector<std::string>{entry};
    for (const auto& f : files) {
      out.push_back(expect_kind(load_task_file(f), "assembly", f).as<AssemblyTask>());
    }
  }
  if (!c.generate.empty()) {
    const GenerateSpec g = parse_generate_spec(c.generate);
    SplitMix64 rng(c.seed ^ 0x9e4e7a7eull);
    for (int i = 0; i < g.count; ++i) {
      GeneratorSettings s;
      s.ops = g.ops_low + static_cast<int>(rng.below(static_cast<uint64_t>(g.ops_high - g.ops_low + 1)));
      s.order_strength = g.strength_low + (g.strength_high - g.strength_low) * rng.unit();
      s.min_time = g.min_time;
      s.max_time = g.max_time;
      s.seed = rng.next();
      AgentAssignment who;
      who.human = task.human;
      who.turns = task.rules.turns;
      who.seed = s.seed;
      AssemblyTask t = to_assembly(generate_product(s), who);
      const int own_limit = t.rules.max_time;  // scaled to the product's work
      t.rules = task.rules;
      t.rules.max_time = std::max(own_limit, task.rules.max_time);
      t.name = fmt::format("generated-{}-{}", i + 1, s.ops);
      out.push_back(std::move(t));
    }
  }
  return out;
}

}  // namespace rarl
