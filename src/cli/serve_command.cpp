// `rarl serve RUN...`: the decision service a cell controller calls (src/serve/).
#include <signal.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <memory>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "serve/http_server.hpp"
#include "util/input_error.hpp"
#include "util/text_file.hpp"

namespace rarl::cli {
namespace {

volatile std::sig_atomic_t stop_requested = 0;

struct Serve {
  std::vector<std::string> runs;
  HttpOptions http;
  std::string token_file;
  ServiceOptions service_options;

  int run() {
    if (!token_file.empty()) {
      std::string t = read_text_file(token_file, "token");
      while (!t.empty() && (t.back() == '\n' || t.back() == '\r' || t.back() == ' ')) t.pop_back();
      if (t.empty()) throw InputError({token_file, 0, 0}, "the token file is empty", "expected the token on its first line");
      http.token = t;
    }
    // SIGTERM and SIGINT end the service cleanly. Their handler only raises a flag (whichever
    // thread receives them: OpenBLAS starts its own before main); a thread of ours watches it.
    struct sigaction on_stop {};
    on_stop.sa_handler = [](int) { stop_requested = 1; };
    sigemptyset(&on_stop.sa_mask);
    sigaction(SIGTERM, &on_stop, nullptr);
    sigaction(SIGINT, &on_stop, nullptr);
    std::vector<std::filesystem::path> dirs(runs.begin(), runs.end());
    DecisionService service(dirs, service_options);
    for (const auto& p : nlohmann::json::parse(service.policies_json())) {
      std::string line = fmt::format("policy {}: {} task '{}'", p["name"].get<std::string>(), p["kind"].get<std::string>(),
                                     p["task"].get<std::string>());
      if (p.contains("worst_case")) {
        const auto& w = p["worst_case"];
        line += w["makespan"].is_null() ? "; no certified bound: " + w["why"].get<std::string>()
                                        : fmt::format("; certified worst-case makespan {}", w["makespan"].get<int>());
      }
      std::cerr << line << "\n";
    }
    const std::string journal = service_options.journal_dir.string();
    if (!journal.empty()) {
      std::cerr << fmt::format("journal {}: {} session{} restored\n", journal, service.restored(), service.restored() == 1 ? "" : "s");
      if (!service.journal_damage().empty())
        std::cerr << "warning: journal " << journal << ": " << service.journal_damage()
                  << "; that line and what followed were cut off, the sessions before it kept\n";
    }
    if (http.host != "127.0.0.1" && http.host != "localhost" && http.token.empty())
      std::cerr << "warning: listening on " << http.host << " without --token-file: anyone who can reach it may drive the robot\n";
    HttpServer server(service, http);
    int port = 0;
    try {
      port = server.bind();
    } catch (const std::runtime_error& e) {
      throw InputError({"--port", 0, 0}, e.what(), "expected a free port");
    }
    std::atomic<bool> done{false};
    std::thread waiter([&] {
      while (!done) {
        if (stop_requested) {
          server.stop();
          return;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    });
    std::cout << fmt::format("http://{}:{}", http.host, port) << std::endl;
    std::cerr << fmt::format("serving {} polic{} on http://{}:{} (SIGTERM or Ctrl-C stops it)\n", runs.size(),
                             runs.size() == 1 ? "y" : "ies", http.host, port);
    server.serve();
    done = true;
    waiter.join();
    std::cerr << "stopped\n";
    return 0;
  }
};

}  // namespace

void add_serve_command(CLI::App& app, std::vector<Command>& commands) {
  auto s = std::make_shared<Serve>();
  CLI::App* cmd = app.add_subcommand("serve", "serve trained robots over HTTP: sessions, reported actions, the robot's next action");
  cmd->add_option("runs", s->runs, "the run folders to serve (each by its folder's name)")->required();
  cmd->add_option("--host", s->http.host, "address to listen on; default 127.0.0.1");
  cmd->add_option("--port", s->http.port, "port; default 8080, 0 for any free one (printed)")->check(CLI::Range(0, 65535));
  cmd->add_option("--journal", s->service_options.journal_dir,
                  "record every accepted change in DIR/journal.jsonl, flushed before each reply; started again on it, the "
                  "service has every session back")
      ->type_name("DIR");
  cmd->add_option("--max-states", s->service_options.runs.max_states,
                  "the exact solver's state limit for an assembly robot's certified bound (searched at start-up); 0: no "
                  "bounds; default 1000000")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--token-file", s->token_file, "require Authorization: Bearer TOKEN, the file's first line")->type_name("FILE");
  cmd->footer(
      "Routes (JSON): GET /healthz; GET /v1/policies; POST /v1/sessions {\"policy\": NAME}; GET and DELETE\n"
      "/v1/sessions/ID; POST /v1/sessions/ID/actions {\"agent\": \"human\"|\"robot\", \"action\": \"U\" or \"start:ID\"};\n"
      "GET /v1/sessions/ID/next; POST /v1/decide {\"policy\": NAME, \"states\": [STATE, ...]}; GET /metrics\n"
      "(Prometheus). A refused action is 409 and changes nothing. Prints its URL on stdout.\n\n"
      "Example:\n  rarl serve runs/gearbox --port 8080 &\n"
      "  curl -s localhost:8080/v1/sessions -d '{\"policy\": \"gearbox\"}'");
  commands.push_back({cmd, [s] { return s->run(); }});
}

}  // namespace rarl::cli
