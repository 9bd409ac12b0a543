// `rarl serve RUN...`: the decision service a cell controller calls (src/serve/).
#include <signal.h>

#include <atomic>
#include <cctype>
#include <chrono>
#include <csignal>
#include <iostream>
#include <memory>
#include <sstream>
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

// The first line of FILE, without surrounding spaces: the one token (named "default").
std::vector<Token> token_from(const std::string& file) {
  const std::string text = read_text_file(file, "token");
  std::string_view line(text);
  line = line.substr(0, line.find('\n'));
  while (!line.empty() && std::isspace(static_cast<unsigned char>(line.front()))) line.remove_prefix(1);
  while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.remove_suffix(1);
  if (line.empty()) throw InputError({file, 1, 0}, "the token file's first line is empty", "expected the token on its first line");
  return {{"default", std::string(line)}};
}

// NAME TOKEN per line ('#' begins a comment): one token per cell controller, each owning the
// sessions it opens.
std::vector<Token> tokens_from(const std::string& file) {
  std::istringstream in(read_text_file(file, "tokens"));
  std::vector<Token> tokens;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    line = line.substr(0, line.find('#'));
    std::istringstream fields(line);
    Token t;
    std::string extra;
    if (!(fields >> t.name)) continue;
    if (!(fields >> t.secret) || (fields >> extra))
      throw InputError({file, number, 0}, "this line is not NAME TOKEN", "expected a name and a token, separated by spaces");
    for (const Token& o : tokens)
      if (o.name == t.name || o.secret == t.secret)
        throw InputError({file, number, 0}, "the name or the token of line " + std::to_string(number) + " is repeated",
                         "expected each controller its own name and token");
    tokens.push_back(std::move(t));
  }
  if (tokens.empty()) throw InputError({file, 0, 0}, "the tokens file names no token", "expected lines NAME TOKEN");
  return tokens;
}

bool is_loopback(const std::string& host) {
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

struct Serve {
  std::vector<std::string> runs;
  HttpOptions http;
  std::string token_file, tokens_file, task_file;
  ServiceOptions service_options;

  int run() {
    if (!token_file.empty() && !tokens_file.empty())
      throw InputError({"--tokens", 0, 0}, "--token-file and --tokens at once", "expected one of them");
    if (!token_file.empty()) http.tokens = token_from(token_file);
    if (!tokens_file.empty()) http.tokens = tokens_from(tokens_file);
    // SIGTERM and SIGINT end the service cleanly. Their handler only raises a flag (whichever
    // thread receives them: OpenBLAS starts its own before main); a thread of ours watches it.
    struct sigaction on_stop {};
    on_stop.sa_handler = [](int) { stop_requested = 1; };
    sigemptyset(&on_stop.sa_mask);
    sigaction(SIGTERM, &on_stop, nullptr);
    sigaction(SIGINT, &on_stop, nullptr);
    std::vector<std::filesystem::path> dirs(runs.begin(), runs.end());
    if (!task_file.empty()) service_options.product = std::make_shared<const TaskFile>(load_task_file(task_file));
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
      const JournalStats j = service.journal_stats();
      std::cerr << fmt::format("journal {}: {} session{} restored from {} record{}\n", journal, service.restored(),
                               service.restored() == 1 ? "" : "s", j.replayed, j.replayed == 1 ? "" : "s");
      if (j.torn_bytes)
        std::cerr << fmt::format("journal {}: cut off a torn last record ({} bytes, never acknowledged)\n", journal, j.torn_bytes);
    }
    if (!is_loopback(http.host) && http.tokens.empty())
      std::cerr << "warning: listening on " << http.host << " without --token-file: anyone who can reach it may drive the robot\n";
    HttpServer server(service, http);
    int port = 0;
    try {
      port = server.bind();
    } catch (const std::runtime_error& e) {
      throw InputError({"--port", 0, 0}, e.what(), "expected a free port on an address of this machine");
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
    const std::string url = url_of(http.host, port);
    std::cout << url << std::endl;
    std::cerr << fmt::format("serving {} polic{} on {} (SIGTERM or Ctrl-C stops it)\n", runs.size(), runs.size() == 1 ? "y" : "ies", url);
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
  cmd->add_option("--task", s->task_file,
                  "serve every run on this product instead of its own (a graph policy's: train.network graph); the journal "
                  "replays each session on the product it was opened on only")
      ->type_name("FILE");
  cmd->add_option("--host", s->http.host, "address to listen on; default 127.0.0.1");
  cmd->add_option("--port", s->http.port, "port; default 8080, 0 for any free one (printed)")->check(CLI::Range(0, 65535));
  cmd->add_option("--journal", s->service_options.journal_dir,
                  "keep every accepted change in DIR (a write-ahead log, on the disk before each reply); started again on "
                  "it, the service has every session back")
      ->type_name("DIR");
  cmd->add_option("--max-states", s->service_options.runs.max_states,
                  "the exact solver's state limit for an assembly robot's certified bound (searched at start-up); 0: no "
                  "bounds; default 1000000")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--token-file", s->token_file, "require Authorization: Bearer TOKEN, the file's first line")->type_name("FILE");
  cmd->add_option("--tokens", s->tokens_file,
                  "require one of several tokens, a line NAME TOKEN each; a session belongs to the token that opened it")
      ->type_name("FILE");
  cmd->add_option("--max-sessions", s->service_options.max_sessions, "sessions held at most (more: 429); default 10000")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--session-idle", s->service_options.session_idle_seconds,
                  "close a session untouched this many seconds; 0: never; default 86400")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--max-decide", s->service_options.max_decide_states, "states in one /v1/decide at most (more: 413); default 10000")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-body", s->http.max_body, "bytes of a request's body at most, sent whole or in chunks (more: 413); default 1048576")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-connections", s->http.max_connections, "connections at once (more: 503 and closed); default 1024")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--request-timeout", s->http.request_timeout,
                  "seconds a request may take to arrive, from its first byte (later: 408); default 10")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--idle-timeout", s->http.idle_timeout, "seconds a kept-alive connection may wait for its next request; default 60")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--workers", s->http.workers, "threads serving requests; default 8")->check(CLI::Range(1, 256));
  cmd->add_option("--journal-compact", s->service_options.journal.compact_bytes,
                  "write a snapshot and start a new journal file once the current one has this many bytes; default 8388608")
      ->check(CLI::PositiveNumber);
  cmd->footer(
      "Routes (JSON): GET /healthz; GET /v1/policies; POST /v1/sessions {\"policy\": NAME}; GET and DELETE\n"
      "/v1/sessions/ID; POST /v1/sessions/ID/actions {\"agent\": \"human\"|\"robot\", \"action\": \"U\" or \"start:ID\"};\n"
      "GET /v1/sessions/ID/next; POST /v1/decide {\"policy\": NAME, \"states\": [STATE, ...]}; GET /metrics\n"
      "(Prometheus). A refused action is 409 and changes nothing; a change the disk refuses is 503 and changes\n"
      "nothing. Prints its URL on stdout.\n\n"
      "Example:\n  rarl serve runs/gearbox --port 8080 &\n"
      "  curl -s localhost:8080/v1/sessions -d '{\"policy\": \"gearbox\"}'");
  commands.push_back({cmd, [s] { return s->run(); }});
}

}  // namespace rarl::cli
