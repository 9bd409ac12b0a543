#include "kinds/assembly/product_import.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <set>

#include <fmt/format.h>

#include "util/input_error.hpp"
#include "util/random.hpp"
#include "util/text_file.hpp"

namespace rarl {
namespace {

// The file as lines, with the published files' quirks taken off: CRLF or CR line ends and a
// trailing DOS end-of-file byte (0x1A). Text after the data (CP437, not UTF-8) stays as bytes;
// nothing past the data is ever interpreted.
struct Lines {
  std::vector<std::string_view> text;
  std::string_view line(size_t i) const { return i < text.size() ? text[i] : std::string_view(); }
};

Lines split_lines(std::string_view bytes) {
  while (!bytes.empty() && bytes.back() == '\x1A') bytes.remove_suffix(1);
  Lines out;
  size_t begin = 0;
  while (begin < bytes.size()) {
    size_t end = bytes.find_first_of("\r\n", begin);
    if (end == std::string_view::npos) end = bytes.size();
    out.text.push_back(bytes.substr(begin, end - begin));
    if (end < bytes.size() && bytes[end] == '\r' && end + 1 < bytes.size() && bytes[end + 1] == '\n') ++end;
    begin = end + 1;
  }
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// The column (1-based) of the first non-blank character of a line.
int column_of(std::string_view line) {
  const size_t i = line.find_first_not_of(" \t");
  return i == std::string_view::npos ? 1 : static_cast<int>(i + 1);
}

// Printable text of a line for messages (bytes outside ASCII shown as '?').
std::string printable(std::string_view s) {
  std::string out;
  for (char c : s.substr(0, 40)) out += (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7E) ? '?' : c;
  return s.size() > 40 ? out + "..." : out;
}

std::optional<long long> whole_number(std::string_view s) {
  s = trim(s);
  long long v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

// "i,j" with optional blanks around either number.
std::optional<std::pair<long long, long long>> arc_of(std::string_view s) {
  const size_t comma = s.find(',');
  if (comma == std::string_view::npos) return std::nullopt;
  const auto i = whole_number(s.substr(0, comma)), j = whole_number(s.substr(comma + 1));
  if (!i || !j) return std::nullopt;
  return std::pair{*i, *j};
}

class GraphBuilder {
 public:
  GraphBuilder(PrecedenceGraph& g) : g_(g) {}

  void time(size_t line, std::string_view text, long long value) {
    if (value < 1 || value > kMaxDuration)
      throw InputError({g_.source, static_cast<int>(line + 1), column_of(text)},
                       fmt::format("task time {} of task {} is out of range", value, g_.times.size() + 1),
                       fmt::format("expected a whole number from 1 to {}", kMaxDuration));
    g_.times.push_back(static_cast<int>(value));
  }

  void arc(size_t line, std::string_view text, long long i, long long j) {
    const long long n = static_cast<long long>(g_.times.size());
    const Location at{g_.source, static_cast<int>(line + 1), column_of(text)};
    if (i < 1 || i > n || j < 1 || j > n)
      throw InputError(at, fmt::format("the arc {},{} names a task that does not exist", i, j),
                       fmt::format("expected task numbers from 1 to {}", n));
    if (i == j) throw InputError(at, fmt::format("the arc {},{} puts a task before itself", i, j), "expected two different tasks");
    if (!seen_.insert({i - 1, j - 1}).second) {
      ++duplicates_;
      return;
    }
    g_.arcs.push_back({static_cast<int>(i - 1), static_cast<int>(j - 1)});
    g_.arc_lines.push_back(static_cast<int>(line + 1));
  }

  void finish() {
    if (duplicates_ > 0)
      g_.warnings.push_back(fmt::format("{} duplicate arc{} dropped", duplicates_, duplicates_ == 1 ? "" : "s"));
    check_acyclic();
  }

 private:
  // Kahn's algorithm; what is left over holds a cycle, which a walk backwards finds.
  void check_acyclic() const {
    const int n = static_cast<int>(g_.times.size());
    std::vector<std::vector<int>> preds(n), succ(n);
    std::vector<int> missing(n, 0);
    for (const auto& [a, b] : g_.arcs) preds[b].push_back(a), succ[a].push_back(b), ++missing[b];
    std::vector<int> ready;
    for (int x = 0; x < n; ++x)
      if (missing[x] == 0) ready.push_back(x);
    int placed = 0;
    while (!ready.empty()) {
      const int x = ready.back();
      ready.pop_back();
      ++placed;
      for (int s : succ[x])
        if (--missing[s] == 0) ready.push_back(s);
    }
    if (placed == n) return;
    int x = 0;
    while (missing[x] == 0) ++x;
    std::vector<int> path, position(n, -1);
    while (position[x] < 0) {  // every left-over task has a left-over predecessor
      position[x] = static_cast<int>(path.size());
      path.push_back(x);
      x = *std::find_if(preds[x].begin(), preds[x].end(), [&](int p) { return missing[p] > 0; });
    }
    std::vector<int> cycle(path.begin() + position[x], path.end());
    std::reverse(cycle.begin(), cycle.end());
    std::string text;
    for (int c : cycle) text += std::to_string(c + 1) + " -> ";
    text += std::to_string(cycle.front() + 1);
    const auto it = std::find(g_.arcs.begin(), g_.arcs.end(), std::pair{cycle.back(), cycle.front()});
    const int line = g_.arc_lines[it - g_.arcs.begin()];
    throw InputError({g_.source, line, 1}, "the precedence graph has a cycle: " + text,
                     "expected an acyclic graph: every task can come after its predecessors");
  }

  PrecedenceGraph& g_;
  std::set<std::pair<int, int>> seen_;
  int duplicates_ = 0;
};

std::string stem_of(const std::string& source) { return std::filesystem::path(source).stem().string(); }

// The next line that is not blank, from `i` on.
size_t skip_blank(const Lines& lines, size_t i) {
  while (i < lines.text.size() && trim(lines.text[i]).empty()) ++i;
  return i;
}

}  // namespace

PrecedenceGraph read_in2(std::string_view bytes, const std::string& source) {
  PrecedenceGraph g{stem_of(source), source, "SALBP .IN2", {}, {}, {}, std::nullopt, std::nullopt, {}};
  const Lines lines = split_lines(bytes);
  GraphBuilder build(g);
  size_t i = skip_blank(lines, 0);
  const auto n = whole_number(lines.line(i));
  if (!n || *n < 1 || *n > kMaxOperations)
    throw InputError({source, static_cast<int>(i + 1), column_of(lines.line(i))},
                     i < lines.text.size() ? "the first line is '" + printable(trim(lines.line(i))) + "'" : "the file is empty",
                     fmt::format("expected the number of tasks, a whole number from 1 to {}", kMaxOperations));
  for (long long task = 1; task <= *n; ++task) {
    i = skip_blank(lines, i + 1);
    if (i >= lines.text.size())
      throw InputError({source, static_cast<int>(lines.text.size()), 0},
                       fmt::format("the file ends after {} of {} task times", task - 1, *n), "expected one task time per line");
    const auto time = whole_number(lines.line(i));
    if (!time)
      throw InputError({source, static_cast<int>(i + 1), column_of(lines.line(i))},
                       fmt::format("the time of task {} is '{}'", task, printable(trim(lines.line(i)))),
                       "expected a whole number of time units");
    build.time(i, lines.line(i), *time);
  }
  // Arcs until the first line that is not "i,j": normally the end mark -1,-1.
  for (++i; i < lines.text.size(); ++i) {
    const std::string_view line = trim(lines.line(i));
    if (line.empty()) continue;
    const auto arc = arc_of(line);
    if (!arc || *arc == std::pair{-1LL, -1LL} || arc->first < 0 || arc->second < 0) break;
    build.arc(i, lines.line(i), arc->first, arc->second);
  }
  if (i >= lines.text.size()) {
    g.warnings.push_back("no end mark -1,-1: the arcs end at the end of the file");
  } else if (arc_of(trim(lines.line(i))) != std::pair{-1LL, -1LL}) {
    g.warnings.push_back(fmt::format("no end mark -1,-1: the arcs end at line {} ('{}')", i + 1, printable(trim(lines.line(i)))));
  } else {
    // What follows the end mark is not part of the graph: free text, or (in one published file)
    // more arcs. Say how many arcs were left out, so nobody is surprised.
    int after = 0;
    for (size_t k = i + 1; k < lines.text.size(); ++k)
      if (const auto arc = arc_of(trim(lines.line(k))); arc && arc->first > 0 && arc->second > 0) ++after;
    if (after > 0)
      g.warnings.push_back(fmt::format("{} arc line{} after the end mark -1,-1 (line {}) ignored: not part of the graph",
                                       after, after == 1 ? "" : "s", i + 1));
  }
  build.finish();
  return g;
}

PrecedenceGraph read_alb(std::string_view bytes, const std::string& source) {
  PrecedenceGraph g{stem_of(source), source, "SALBPGen .alb", {}, {}, {}, std::nullopt, std::nullopt, {}};
  const Lines lines = split_lines(bytes);
  GraphBuilder build(g);
  std::optional<long long> n;
  std::vector<int> times;
  std::vector<bool> have_time;
  bool ended = false, saw_times = false;
  struct PendingArc {
    size_t line;
    long long i, j;
  };
  std::vector<PendingArc> arcs;
  std::string section;
  size_t times_line = 0;
  for (size_t i = 0; i < lines.text.size() && !ended; ++i) {
    const std::string_view line = trim(lines.line(i));
    if (line.empty()) continue;
    const Location at{source, static_cast<int>(i + 1), column_of(lines.line(i))};
    if (line.front() == '<') {
      section = std::string(line);
      if (section == "<end>") ended = true;
      else if (section != "<number of tasks>" && section != "<cycle time>" && section != "<order strength>" &&
               section != "<task times>" && section != "<precedence relations>")
        g.warnings.push_back(fmt::format("section {} (line {}) ignored", printable(section), i + 1));
      if (section == "<task times>") saw_times = true, times_line = i;
      continue;
    }
    if (section.empty())
      throw InputError(at, "data before the first section: '" + printable(line) + "'", "expected a section name such as <number of tasks>");
    if (section == "<number of tasks>") {
      n = whole_number(line);
      if (!n || *n < 1 || *n > kMaxOperations)
        throw InputError(at, "the number of tasks is '" + printable(line) + "'",
                         fmt::format("expected a whole number from 1 to {}", kMaxOperations));
      times.assign(*n, 0);
      have_time.assign(*n, false);
    } else if (section == "<cycle time>") {
      g.cycle_time = whole_number(line);
      if (!g.cycle_time) throw InputError(at, "the cycle time is '" + printable(line) + "'", "expected a whole number");
    } else if (section == "<order strength>") {
      std::string text(line);
      std::replace(text.begin(), text.end(), ',', '.');  // the files write a decimal comma: 0,268
      double os = 0;
      const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), os);
      if (ec != std::errc() || end != text.data() + text.size() || os < 0 || os > 1)
        throw InputError(at, "the order strength is '" + printable(line) + "'", "expected a number from 0 to 1, such as 0,268");
      g.order_strength = os;
    } else if (section == "<task times>") {
      if (!n) throw InputError(at, "task times before the number of tasks", "expected <number of tasks> first");
      const size_t blank = line.find_first_of(" \t");
      const auto id = whole_number(line.substr(0, blank));
      const auto time = blank == std::string_view::npos ? std::nullopt : whole_number(line.substr(blank));
      if (!id || !time) throw InputError(at, "the task time line is '" + printable(line) + "'", "expected 'TASK TIME', such as '3 42'");
      if (*id < 1 || *id > *n) throw InputError(at, fmt::format("task {} does not exist", *id), fmt::format("expected tasks 1 to {}", *n));
      if (have_time[*id - 1]) throw InputError(at, fmt::format("task {} has two task times", *id), "expected one line per task");
      if (*time < 1 || *time > kMaxDuration)
        throw InputError(at, fmt::format("task time {} of task {} is out of range", *time, *id),
                         fmt::format("expected a whole number from 1 to {}", kMaxDuration));
      times[*id - 1] = static_cast<int>(*time);
      have_time[*id - 1] = true;
    } else if (section == "<precedence relations>") {
      const auto arc = arc_of(line);
      if (!arc) throw InputError(at, "the precedence line is '" + printable(line) + "'", "expected 'i,j': task i before task j");
      arcs.push_back({i, arc->first, arc->second});
    }
  }
  if (!n) throw InputError({source, 0, 0}, "the file has no <number of tasks>", "expected a SALBPGen .alb file");
  if (!saw_times) throw InputError({source, 0, 0}, "the file has no <task times>", "expected one 'TASK TIME' line per task");
  for (long long x = 0; x < *n; ++x)
    if (!have_time[x])
      throw InputError({source, static_cast<int>(times_line + 1), 1}, fmt::format("task {} has no task time", x + 1),
                       "expected one 'TASK TIME' line per task");
  if (!ended) g.warnings.push_back("no <end> section: read to the end of the file");
  g.times = times;  // each checked where it was read
  for (const auto& a : arcs) build.arc(a.line, lines.line(a.line), a.i, a.j);
  build.finish();
  return g;
}

PrecedenceGraph read_precedence_file(const std::string& path) {
  // The files are read as bytes: they are not UTF-8 past their data.
  const std::string bytes = read_text_file(path, "precedence graph");
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".alb") return read_alb(bytes, path);
  if (ext == ".in2") return read_in2(bytes, path);
  const size_t first = bytes.find_first_not_of(" \t\r\n");
  return first != std::string::npos && bytes[first] == '<' ? read_alb(bytes, path) : read_in2(bytes, path);
}

AssemblyTask to_assembly(const PrecedenceGraph& g, const AgentAssignment& who) {
  const int n = static_cast<int>(g.times.size());
  AssemblyTask t;
  t.name = g.name.empty() ? "product" : g.name;
  // Which operations only one agent can do: a seeded shuffle, the first shares of it.
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  SplitMix64 rng(who.seed);
  for (int i = n - 1; i > 0; --i) std::swap(order[i], order[rng.below(static_cast<uint64_t>(i) + 1)]);
  const int human_only = static_cast<int>(std::lround(who.human_only * n));
  const int robot_only = std::min(n - human_only, static_cast<int>(std::lround(who.robot_only * n)));
  std::vector<char> only(n, 0);  // 'h', 'r' or 0
  for (int k = 0; k < human_only; ++k) only[order[k]] = 'h';
  for (int k = human_only; k < human_only + robot_only; ++k) only[order[k]] = 'r';
  int64_t longest = 0;
  for (int i = 0; i < n; ++i) {
    Operation op;
    op.id = std::to_string(i + 1);
    const double robot_time = std::ceil(who.robot_factor * g.times[i] - 1e-9);
    const int robot = static_cast<int>(std::clamp(robot_time, 1.0, static_cast<double>(kMaxDuration)));
    if (only[i] != 'r') op.duration.human = g.times[i];
    if (only[i] != 'h') op.duration.robot = robot;
    longest += std::max(op.duration.human, op.duration.robot);
    t.operations.push_back(std::move(op));
  }
  for (const auto& [a, b] : g.arcs) t.operations[b].after.push_back(a);
  for (auto& op : t.operations) std::sort(op.after.begin(), op.after.end());
  t.human = who.human;
  t.rules.turns = who.turns;
  // Long enough for any sensible schedule to finish: four times all work at the slower agent.
  t.rules.max_time = static_cast<int>(std::clamp<int64_t>(4 * longest, 1000, kMaxTime));
  t.description = fmt::format("{} operations, {} precedence arcs, order strength {:.3f}", n, g.arcs.size(), order_strength(t));
  t.source = fmt::format("{} ({}); robot time = ceil({:g} x task time); {} human-only, {} robot-only operations (seed {})",
                         g.source, g.format, who.robot_factor, human_only, robot_only, who.seed);
  return t;
}

PrecedenceGraph generate_product(const GeneratorSettings& s) {
  if (s.ops < 1 || s.ops > kMaxOperations) throw std::invalid_argument("generate_product: ops out of range");
  const int n = s.ops, words = (n + 63) / 64;
  SplitMix64 rng(s.seed);
  PrecedenceGraph g;
  g.name = fmt::format("gen-n{}-os{:02d}-s{}", n, static_cast<int>(std::lround(s.order_strength * 100)), s.seed);
  g.format = "rarl generator";
  for (int i = 0; i < n; ++i)
    g.times.push_back(s.min_time + static_cast<int>(rng.below(static_cast<uint64_t>(s.max_time - s.min_time) + 1)));
  // desc[x]: the operations after x in the transitive closure; anc[x] the ones before it.
  std::vector<uint64_t> desc(static_cast<size_t>(n) * words, 0), anc(static_cast<size_t>(n) * words, 0);
  auto bit = [](const std::vector<uint64_t>& v, int row, int col, int w) { return (v[static_cast<size_t>(row) * w + col / 64] >> (col % 64)) & 1u; };
  const double pairs = n < 2 ? 1.0 : static_cast<double>(n) * (n - 1) / 2;
  int64_t ordered = 0;
  // Arcs go from a lower to a higher number, so the numbering stays topological. A candidate
  // that would overshoot the target by more than one pair in a hundred is passed over while
  // others remain to try; the achieved order strength is reported, never assumed.
  int misses = 0;  // candidates passed over since the last arc
  while (n >= 2 && ordered < s.order_strength * pairs && misses < 50 * n) {
    int u = static_cast<int>(rng.below(n)), v = static_cast<int>(rng.below(n));
    if (u == v) continue;
    if (u > v) std::swap(u, v);
    if (bit(desc, u, v, words)) {
      ++misses;
      continue;
    }
    // New pairs: every ancestor of u (and u) now precedes v and every descendant of v.
    std::vector<int> before{u}, after{v};
    for (int a = 0; a < u; ++a)
      if (bit(anc, u, a, words)) before.push_back(a);
    for (int d = v + 1; d < n; ++d)
      if (bit(desc, v, d, words)) after.push_back(d);
    int64_t added = 0;
    for (int a : before)
      for (int d : after) added += !bit(desc, a, d, words);
    if ((ordered + added) / pairs > s.order_strength + 0.01 && misses < 25 * n) {
      ++misses;
      continue;
    }
    misses = 0;
    for (int a : before)
      for (int d : after) {
        desc[static_cast<size_t>(a) * words + d / 64] |= uint64_t{1} << (d % 64);
        anc[static_cast<size_t>(d) * words + a / 64] |= uint64_t{1} << (a % 64);
      }
    ordered += added;
    g.arcs.push_back({u, v});
    g.arc_lines.push_back(0);
  }
  g.order_strength = ordered / pairs;
  // Keep only direct arcs, as the benchmark files list them: u->v is redundant when some other
  // successor w of u already precedes v.
  std::sort(g.arcs.begin(), g.arcs.end());  // each operation's arcs now lie together
  std::vector<std::pair<int, int>> direct;
  for (size_t first = 0, last = 0; first < g.arcs.size(); first = last) {
    while (last < g.arcs.size() && g.arcs[last].first == g.arcs[first].first) ++last;
    for (size_t i = first; i < last; ++i) {
      bool redundant = false;
      for (size_t j = first; j < last && !redundant; ++j)
        redundant = j != i && bit(desc, g.arcs[j].second, g.arcs[i].second, words);
      if (!redundant) direct.push_back(g.arcs[i]);
    }
  }
  g.arcs = direct;
  g.arc_lines.assign(direct.size(), 0);
  g.source = fmt::format("rarl assembly generate --ops {} --order-strength {:g} --seed {}", n, s.order_strength, s.seed);
  return g;
}

}  // namespace rarl
