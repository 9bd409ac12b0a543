#include "kinds/assembly/solve/milp.hpp"

#include <Cbc_C_Interface.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

#include <fmt/format.h>

#include "kinds/assembly/solve/baselines.hpp"
#include "util/shared_library.hpp"

namespace rarl {
namespace {

// CBC's C interface, loaded the first time a programme is solved (RARL_CBC_LIBRARY: the library
// this was built against), so that the commands that never solve one do not load CBC and the
// dozen libraries under it.
#define RARL_CBC_FUNCTION(name) decltype(&Cbc_##name) name = library.function<decltype(Cbc_##name)>("Cbc_" #name)
struct Cbc {
  SharedLibrary library{RARL_CBC_LIBRARY};
  RARL_CBC_FUNCTION(newModel);
  RARL_CBC_FUNCTION(deleteModel);
  RARL_CBC_FUNCTION(setLogLevel);
  RARL_CBC_FUNCTION(setParameter);
  RARL_CBC_FUNCTION(setMaximumSeconds);
  RARL_CBC_FUNCTION(loadProblem);
  RARL_CBC_FUNCTION(setInteger);
  RARL_CBC_FUNCTION(setMIPStartI);
  RARL_CBC_FUNCTION(solve);
  RARL_CBC_FUNCTION(isProvenOptimal);
  RARL_CBC_FUNCTION(getColSolution);
  RARL_CBC_FUNCTION(getObjValue);
  RARL_CBC_FUNCTION(getBestPossibleObjValue);
  RARL_CBC_FUNCTION(isSecondsLimitReached);
};
#undef RARL_CBC_FUNCTION

const Cbc& loaded_cbc() {
  static const Cbc cbc;
  return cbc;
}

// A programme's columns and rows (each "sum of terms >= rhs"), loaded into CBC in one call.
class MatrixBuilder {
 public:
  int column(double lo, double hi, double objective, bool integer) {
    lo_.push_back(lo), hi_.push_back(hi), objective_.push_back(objective), integer_.push_back(integer);
    return static_cast<int>(lo_.size()) - 1;
  }
  void row(std::initializer_list<std::pair<int, double>> terms, double rhs) {
    for (const auto& [c, v] : terms)
      if (v != 0) entries_.push_back({c, static_cast<int>(rhs_.size()), v});
    rhs_.push_back(rhs);
  }
  int columns() const { return static_cast<int>(lo_.size()); }
  int rows() const { return static_cast<int>(rhs_.size()); }

  void load(const Cbc& cbc, Cbc_Model* m) {
    // Column-major (CSC) arrays, as Cbc_loadProblem takes them.
    std::stable_sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) { return a.col < b.col; });
    std::vector<CoinBigIndex> start(lo_.size() + 1, 0);
    std::vector<int> index;
    std::vector<double> value;
    index.reserve(entries_.size()), value.reserve(entries_.size());
    for (const Entry& e : entries_) ++start[e.col + 1], index.push_back(e.row), value.push_back(e.value);
    for (size_t c = 0; c < lo_.size(); ++c) start[c + 1] += start[c];
    const std::vector<double> row_hi(rhs_.size(), std::numeric_limits<double>::max());
    cbc.loadProblem(m, columns(), rows(), start.data(), index.data(), value.data(), lo_.data(), hi_.data(), objective_.data(),
                    rhs_.data(), row_hi.data());
    for (int c = 0; c < columns(); ++c)
      if (integer_[c]) cbc.setInteger(m, c);
  }

 private:
  struct Entry {
    int col, row;
    double value;
  };
  std::vector<double> lo_, hi_, objective_, rhs_;
  std::vector<bool> integer_;
  std::vector<Entry> entries_;
};

// What CBC's solve left, as the parent process reads it from the child that ran it: a fixed
// header, then the columns' values when there is a solution.
struct CbcHeader {
  bool optimal = false, time_limit = false, has_solution = false;
  double objective = 0, bound = -std::numeric_limits<double>::infinity();
};
struct CbcOutcome {
  bool answered = false;  // false: no answer from the child (killed at the deadline, or died)
  bool killed = false;    // the deadline came first
  CbcHeader head;
  std::vector<double> solution;
};

CbcOutcome read_outcome(const Cbc& cbc, Cbc_Model* m, int columns) {
  CbcOutcome o;
  o.answered = true;
  o.head.optimal = cbc.isProvenOptimal(m) != 0;
  o.head.time_limit = cbc.isSecondsLimitReached(m) != 0;
  o.head.bound = cbc.getBestPossibleObjValue(m);
  if (const double* sol = cbc.getColSolution(m)) {
    o.head.has_solution = true;
    o.head.objective = cbc.getObjValue(m);
    o.solution.assign(sol, sol + columns);
  }
  return o;
}

bool write_all(int fd, const void* data, size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n, size -= static_cast<size_t>(n);
  }
  return true;
}

// CBC keeps its time limit between branch-and-bound nodes only: on a 297-operation product its
// root LP alone ran 4-8 s past a 3 s limit. So it solves in a child process, which is killed if
// it has not answered by the deadline; the parent then knows only what it knew before (the
// starting schedule and the lower bound given), and the limit bounds the command.
CbcOutcome solve_before(const Cbc& cbc, Cbc_Model* m, int columns, std::chrono::steady_clock::time_point deadline) {
  const auto in_this_process = [&] {  // no child to be had: the limit as CBC keeps it
    cbc.solve(m);
    return read_outcome(cbc, m, columns);
  };
  int out[2];
  if (::pipe2(out, O_CLOEXEC) != 0) return in_this_process();
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(out[0]), ::close(out[1]);
    return in_this_process();
  }
  if (child == 0) {
    ::close(out[0]);
    const CbcOutcome o = in_this_process();
    const bool sent = write_all(out[1], &o.head, sizeof o.head) &&
                      write_all(out[1], o.solution.data(), o.solution.size() * sizeof(double));
    ::_exit(sent ? 0 : 1);
  }
  ::close(out[1]);
  CbcOutcome o;
  std::string bytes;
  char buffer[1 << 16];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
    pollfd p{out[0], POLLIN, 0};
    const int ready = left > 0 ? ::poll(&p, 1, static_cast<int>(left)) : 0;
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0) o.killed = true;
    if (ready <= 0) break;
    const ssize_t n = ::read(out[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // the child's answer is complete (or it died)
    bytes.append(buffer, static_cast<size_t>(n));
  }
  ::close(out[0]);
  ::kill(child, SIGKILL);  // (gone already when it answered)
  while (::waitpid(child, nullptr, 0) < 0 && errno == EINTR) {
  }
  if (bytes.size() < sizeof o.head) return o;
  std::memcpy(&o.head, bytes.data(), sizeof o.head);
  const size_t values = o.head.has_solution ? static_cast<size_t>(columns) : 0;
  if (bytes.size() != sizeof o.head + values * sizeof(double)) {
    o.head = CbcHeader{};  // a torn answer: none
    return o;
  }
  o.solution.resize(values);
  std::memcpy(o.solution.data(), bytes.data() + sizeof o.head, values * sizeof(double));
  o.answered = true;
  return o;
}

}  // namespace

MilpResult solve_nominal_milp(const AssemblyTask& t, const TimedPlan& start, int lower, double time_limit) {
  const Cbc& cbc = loaded_cbc();
  const auto begin = std::chrono::steady_clock::now();
  const int n = t.size();
  const double M = start.makespan;  // no operation of an optimal schedule ends later
  std::unique_ptr<Cbc_Model, void (*)(Cbc_Model*)> model(cbc.newModel(), cbc.deleteModel);
  Cbc_Model* m = model.get();
  cbc.setLogLevel(m, 0);
  cbc.setParameter(m, "threads", "1");
  cbc.setMaximumSeconds(m, time_limit);

  // Columns: C, then S_x and y_x (1: the robot does x) per operation, then o_xz per pair. The
  // matrix is collected here and loaded at once: CBC's addRow copies the whole matrix each
  // time, which took minutes for the tens of thousands of rows of a 297-operation product.
  const std::vector<int> tail = tail_lengths(t);
  std::vector<int> head(n, 0);
  for (OpIndex x : t.topological_order())
    for (OpIndex q : t.op(x).after) head[x] = std::max(head[x], head[q] + t.op(q).min_duration());
  MatrixBuilder b;
  b.column(lower, M, 1.0, false);
  auto S = [](int x) { return 1 + 2 * x; };
  auto Y = [](int x) { return 2 + 2 * x; };
  for (int x = 0; x < n; ++x) {
    const Operation& op = t.op(x);
    b.column(head[x], M - (tail[x] - op.min_duration()), 0.0, false);
    b.column(op.can(Agent::human) ? 0 : 1, op.can(Agent::robot) ? 1 : 0, 0.0, true);
  }
  // p_x = h_x + (r_x - h_x) y_x; an agent without a duration is excluded by y's bounds.
  auto r_of = [&](int x) { return static_cast<double>(t.op(x).can(Agent::robot) ? t.op(x).duration.robot : 0); };
  auto h_of = [&](int x) { return static_cast<double>(t.op(x).can(Agent::human) ? t.op(x).duration.human : 0); };
  for (int x = 0; x < n; ++x) {
    for (OpIndex q : t.op(x).after) b.row({{S(x), 1}, {S(q), -1}, {Y(q), -(r_of(q) - h_of(q))}}, h_of(q));
    b.row({{0, 1}, {S(x), -1}, {Y(x), -(r_of(x) - h_of(x))}}, h_of(x));
  }
  // Pairs the precedence leaves unordered: on the same agent, one goes first.
  const auto succ = t.successors();
  std::vector<std::vector<char>> before(n, std::vector<char>(n, 0));
  const auto order = t.topological_order();
  for (auto it = order.rbegin(); it != order.rend(); ++it)
    for (OpIndex s : succ[*it]) {
      before[*it][s] = 1;
      for (int z = 0; z < n; ++z) before[*it][z] |= before[s][z];
    }
  struct Pair {
    int x, z, col;
  };
  std::vector<Pair> pairs;
  for (int x = 0; x < n; ++x)
    for (int z = x + 1; z < n; ++z) {
      if (before[x][z] || before[z][x]) continue;
      const bool both_robot = t.op(x).can(Agent::robot) && t.op(z).can(Agent::robot);
      const bool both_human = t.op(x).can(Agent::human) && t.op(z).can(Agent::human);
      if (!both_robot && !both_human) continue;
      const int o = b.column(0, 1, 0.0, true);
      pairs.push_back({x, z, o});
      if (both_robot) {
        b.row({{S(z), 1}, {S(x), -1}, {o, -M}, {Y(x), -M}, {Y(z), -M}}, r_of(x) - 3 * M);
        b.row({{S(x), 1}, {S(z), -1}, {o, M}, {Y(x), -M}, {Y(z), -M}}, r_of(z) - 2 * M);
      }
      if (both_human) {
        b.row({{S(z), 1}, {S(x), -1}, {o, -M}, {Y(x), M}, {Y(z), M}}, h_of(x) - M);
        b.row({{S(x), 1}, {S(z), -1}, {o, M}, {Y(x), M}, {Y(z), M}}, h_of(z));
      }
    }
  b.load(cbc, m);
  const int col = b.columns();
  const int rows = b.rows();

  // The list schedule as the starting solution.
  std::vector<double> value(col, 0.0);
  std::vector<int> index(col);
  for (int c = 0; c < col; ++c) index[c] = c;
  value[0] = start.makespan;
  std::vector<int> s_of(n, 0);
  for (const auto& w : start.schedule.work) {
    s_of[w.op] = w.start;
    value[S(w.op)] = w.start;
    value[Y(w.op)] = w.agent == Agent::robot ? 1 : 0;
  }
  for (const auto& p : pairs) value[p.col] = s_of[p.x] <= s_of[p.z] ? 1 : 0;
  cbc.setMIPStartI(m, col, index.data(), value.data());

  // A moment past CBC's own limit for it to stop there and say what it proved.
  const auto deadline = begin + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                    std::chrono::duration<double>(time_limit + 0.5));
  const CbcOutcome solved = solve_before(cbc, m, col, deadline);
  MilpResult out;
  out.binaries = static_cast<int>(pairs.size()) + n;
  out.rows = rows;
  out.optimal = solved.head.optimal;
  out.plan = start;
  const double* sol = solved.head.has_solution ? solved.solution.data() : nullptr;
  if (sol && solved.head.objective < start.makespan - 0.5) {
    // The programme's starts may be fractional: keep its assignment and order, left-shifted.
    std::vector<double> priority(n);
    std::vector<Agent> agents(n);
    for (int x = 0; x < n; ++x) {
      priority[x] = -sol[S(x)];
      agents[x] = sol[Y(x)] > 0.5 ? Agent::robot : Agent::human;
    }
    TimedPlan shifted = serial_schedule(t, priority, &agents);
    if (shifted.makespan < out.plan.makespan) out.plan = std::move(shifted);
  }
  out.upper = out.plan.makespan;
  const double bound = solved.head.bound;
  out.lower = std::max(lower, std::isfinite(bound) ? static_cast<int>(std::ceil(bound - 1e-6)) : lower);
  if (out.optimal) out.lower = std::max(out.lower, out.upper);
  out.lower = std::min(out.lower, out.upper);
  out.status = out.optimal            ? "optimal"
               : solved.killed       ? fmt::format("stopped at the time limit of {:g} s (CBC, which keeps it between branch-and-bound nodes only, had not stopped)", time_limit)
               : !solved.answered    ? std::string("stopped: CBC ended without an answer")
               : solved.head.time_limit ? fmt::format("time limit of {:g} s reached", time_limit)
                                     : "stopped";
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  return out;
}

}  // namespace rarl
