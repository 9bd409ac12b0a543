#include "cli/rank_launcher.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <optional>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "rl/collective.hpp"
#include "util/input_error.hpp"

extern char** environ;

namespace rarl::cli {
namespace {

// A port free on loopback now (the kernel's choice), for rank 0's store.
int free_port() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw std::runtime_error("cannot open a socket");
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  const bool ok = bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
                  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0;
  close(fd);
  if (!ok) throw std::runtime_error("cannot find a free loopback port");
  return ntohs(a.sin_port);
}

std::string how_it_ended(int status) {
  if (WIFSIGNALED(status)) return fmt::format("was killed by signal {} ({})", WTERMSIG(status), strsignal(WTERMSIG(status)));
  return fmt::format("exited with code {}", WEXITSTATUS(status));
}

}  // namespace

std::vector<std::string> command_line_of_a_rank() {
  if (const char* w = std::getenv("WORLD_SIZE"); w && *w)
    throw InputError({"--nproc", 0, 0}, "WORLD_SIZE is set: this process is already one rank of a run started elsewhere",
                     "--nproc without the torchrun variables (MASTER_ADDR, MASTER_PORT, WORLD_SIZE, RANK), or those without --nproc");
  std::ifstream in("/proc/self/cmdline", std::ios::binary);  // as the kernel keeps it
  const std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::string> args;
  bool value_of_nproc = false;
  for (size_t at = 0; at < all.size();) {
    const size_t end = all.find('\0', at);
    const std::string arg = all.substr(at, end - at);
    at = end == std::string::npos ? all.size() : end + 1;
    if (value_of_nproc) value_of_nproc = false;
    else if (arg == "--nproc") value_of_nproc = true;
    else if (arg.rfind("--nproc=", 0) != 0) args.push_back(arg);
  }
  return args;
}

int launch_ranks(int nproc, const std::vector<std::string>& arguments) {
  const double grace_seconds = rank_timeout_from_environment() + 5;
  const int port = free_port();
  std::vector<char*> argv;
  for (const auto& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::vector<pid_t> pids(nproc, -1);
  for (int rank = 0; rank < nproc; ++rank) {
    std::vector<std::string> env;
    for (char** e = environ; *e; ++e) {
      const std::string v = *e;
      auto sets = [&v](const char* name) { return v.rfind(name, 0) == 0; };
      if (!sets("MASTER_ADDR=") && !sets("MASTER_PORT=") && !sets("WORLD_SIZE=") && !sets("RANK=") && !sets("LOCAL_RANK="))
        env.push_back(v);
    }
    env.push_back("MASTER_ADDR=127.0.0.1");
    env.push_back(fmt::format("MASTER_PORT={}", port));
    env.push_back(fmt::format("WORLD_SIZE={}", nproc));
    env.push_back(fmt::format("RANK={}", rank));
    env.push_back(fmt::format("LOCAL_RANK={}", rank));
    std::vector<char*> envp;
    for (auto& v : env) envp.push_back(v.data());
    envp.push_back(nullptr);
    if (posix_spawn(&pids[rank], "/proc/self/exe", nullptr, nullptr, argv.data(), envp.data()) != 0) {
      for (int r = 0; r < rank; ++r) kill(pids[r], SIGTERM);
      throw std::runtime_error(fmt::format("cannot start rank {}", rank));
    }
  }
  // Wait for every rank; after the first failure the others get `grace_seconds` to notice
  // (their own timeout names the loss) before they are stopped.
  using Clock = std::chrono::steady_clock;
  int running = nproc, failed = -1, code = 0;
  Clock::time_point deadline{};
  while (running > 0) {
    int status = 0;
    const pid_t pid = waitpid(-1, &status, failed < 0 ? 0 : WNOHANG);
    if (pid > 0) {
      int rank = 0;
      while (rank < nproc && pids[rank] != pid) ++rank;
      if (rank == nproc) continue;
      pids[rank] = -1, --running;
      const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
      if (!ok && failed < 0) {
        failed = rank, code = WIFEXITED(status) ? WEXITSTATUS(status) : 4;
        std::cerr << fmt::format("rarl --nproc: rank {} of {} {}\n", rank, nproc, how_it_ended(status));
        deadline = Clock::now() + std::chrono::milliseconds(static_cast<int64_t>(grace_seconds * 1000));
      }
      continue;
    }
    if (failed >= 0 && Clock::now() > deadline) {  // (a blocking wait interrupted is no failure)
      for (int r = 0; r < nproc; ++r)
        if (pids[r] > 0) {
          std::cerr << fmt::format("rarl --nproc: stopping rank {}, still running {:.0f} s after rank {} failed\n", r,
                                   grace_seconds, failed);
          kill(pids[r], SIGKILL);
        }
      deadline = Clock::time_point::max();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return code;
}

int run_as_a_rank(const std::function<int(Collective*)>& body, std::string_view after_loss) {
  const std::optional<Rendezvous> rendezvous = rendezvous_from_environment();
  const std::unique_ptr<Collective> ranks = rendezvous ? join_ranks(*rendezvous) : nullptr;
  try {
    return body(ranks.get());
  } catch (const RanksLost& e) {
    std::cerr << "error: " << e.what() << "\n";
    if (!after_loss.empty()) std::cerr << after_loss << "\n";
    return 4;
  }
}

}  // namespace rarl::cli
