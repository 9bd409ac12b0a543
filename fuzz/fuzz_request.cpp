// libFuzzer target: any bytes as a request to the decision service. The first byte picks the
// route (live sessions' ids filled in), the rest is the body — or, for the last route, the path.
// What must hold: every reply is JSON (unless it says it is the metrics' text) with a status the API defines —
// never a 500, which would be a bug — and nothing crashes, hangs or trips a sanitizer.
// Two tiny runs (an assembly, a grid) are trained once, at start-up, in a temporary folder.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "core/task_file.hpp"
#include "rl/trainer.hpp"
#include "serve/decision_service.hpp"

namespace {

namespace fs = std::filesystem;


struct Fixture {
  fs::path root = fs::temp_directory_path() / ("rarl_fuzz_request_" + std::to_string(getpid()));
  std::unique_ptr<rarl::DecisionService> service;
  std::string ids[2];  // a live session of each policy
  uint64_t inputs = 0;

  Fixture() {
    fs::remove_all(root);
    rarl::TrainConfig c;
    c.num_games = 8;
    c.rollout_steps = 16;
    c.total_steps = 512;
    rarl::Trainer(c, rarl::load_task_file(RARL_SOURCE_DIR "/tasks/gearbox_assembly.yaml"), root / "gearbox").run();
    rarl::Trainer(c, rarl::builtin_task(), root / "grid").run();
    service = std::make_unique<rarl::DecisionService>(std::vector<fs::path>{root / "gearbox", root / "grid"});
    open();
  }
  ~Fixture() { fs::remove_all(root); }

  // Fresh sessions, so that inputs keep meeting episodes in progress rather than ended ones.
  void open() {
    for (auto& id : ids)
      if (!id.empty()) service->handle("DELETE", "/v1/sessions/" + id, "");
    ids[0] = nlohmann::json::parse(service->handle("POST", "/v1/sessions", R"({"policy": "gearbox"})").body)["session"];
    ids[1] = nlohmann::json::parse(service->handle("POST", "/v1/sessions", R"({"policy": "grid"})").body)["session"];
  }
};

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "fuzz_request: %s\n", what.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static Fixture f;
  if (size == 0) return 0;
  const std::string rest(reinterpret_cast<const char*>(data) + 1, size - 1);
  const std::string& id = f.ids[data[0] & 1];
  std::string method = "POST", path, body = rest;
  switch ((data[0] >> 1) % 7) {
    case 0: path = "/v1/sessions"; break;
    case 1: path = "/v1/decide"; break;
    case 2: path = "/v1/sessions/" + id + "/actions"; break;
    case 3: method = "GET", path = "/v1/sessions/" + id + "/next", body.clear(); break;
    case 4: method = "GET", path = "/v1/sessions/" + id, body.clear(); break;
    case 5: method = "GET", path = "/metrics", body.clear(); break;
    default: method = (data[0] & 0x80) ? "GET" : "DELETE", path = rest, body.clear(); break;
  }
  const rarl::ServiceReply r = f.service->handle(method, path, body);
  if (r.status >= 500 || (r.status != 200 && r.status != 201 && r.status != 400 && r.status != 404 && r.status != 405 &&
                          r.status != 409 && r.status != 413 && r.status != 429))
    fail(method + " " + path.substr(0, 200) + " -> " + std::to_string(r.status) + " " + r.body.substr(0, 500));
  if (r.content_type == "application/json" && !nlohmann::json::accept(r.body))
    fail("a reply that is not JSON: " + r.body.substr(0, 500));
  if (r.status == 201) f.service->handle("DELETE", "/v1/sessions/" + nlohmann::json::parse(r.body)["session"].get<std::string>(), "");
  if (++f.inputs % 256 == 0 || (method == "DELETE" && r.status == 200)) f.open();
  return 0;
}
