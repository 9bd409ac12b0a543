// libFuzzer target: any bytes as a task file. The first byte picks the reader — a YAML task of
// either kind, a Scholl .IN2 graph, a SALBPGen .alb instance — the rest is the file. What must
// hold: bad input is an InputError and nothing else (any other exception ends the process, and
// libFuzzer reports it), a task that loads survives its round trip through to_yaml unchanged,
// and its game can be built and reset.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "core/kind.hpp"
#include "kinds/assembly/product_import.hpp"
#include "util/input_error.hpp"

namespace {

[[noreturn]] void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_task_file: %s\n%s\n", what, detail.c_str());
  std::abort();
}

void yaml_task(std::string_view text) {
  const rarl::TaskFile task = rarl::load_task_text(text, "<fuzz>");
  const std::string yaml = rarl::to_yaml(task);
  std::string again;
  try {
    again = rarl::to_yaml(rarl::load_task_text(yaml, "<round trip>"));
  } catch (const rarl::InputError& e) {
    fail("a loaded task does not load again from its own YAML", std::string(e.what()) + "\n" + yaml);
  }
  // Every key is written, so a task that changed would write other YAML.
  if (again != yaml) fail("the round trip through to_yaml changed the task", yaml + "\n---\n" + again);
  task.kind().make_environment(task, {})->reset(1);
}

void product(std::string_view bytes, bool in2) {
  const rarl::PrecedenceGraph g = in2 ? rarl::read_in2(bytes, "<fuzz>.IN2") : rarl::read_alb(bytes, "<fuzz>.alb");
  if (g.times.empty() || g.times.size() > static_cast<size_t>(rarl::kMaxOperations)) return;
  rarl::AgentAssignment who;
  who.human_only = who.robot_only = 0.2;
  (void)rarl::to_assembly(g, who);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string_view rest(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    switch (data[0] % 3) {
      case 0: yaml_task(rest); break;
      case 1: product(rest, true); break;
      default: product(rest, false); break;
    }
  } catch (const rarl::InputError&) {
    // Bad input, reported as it should be.
  }
  return 0;
}
