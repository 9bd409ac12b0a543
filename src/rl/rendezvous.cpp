// The rendezvous from the environment, as torchrun sets it (rl/collective.hpp).
#include <cstdlib>
#include <string>

#include "rl/collective.hpp"
#include "util/input_error.hpp"

namespace rarl {
namespace {

const char* variable(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? v : nullptr;
}

// The integer in variable `name`, within [low, high]; `fallback` when unset and allowed.
long number(const char* name, long low, long high, std::optional<long> fallback = std::nullopt) {
  const char* v = variable(name);
  if (!v) {
    if (fallback) return *fallback;
    throw InputError({std::string("environment variable ") + name, 0, 0}, "is not set, but WORLD_SIZE is",
                     "MASTER_ADDR, MASTER_PORT, WORLD_SIZE and RANK all set (as torchrun sets them), or none");
  }
  char* end = nullptr;
  const long n = std::strtol(v, &end, 10);
  if (*end != '\0' || end == v || n < low || n > high)
    throw InputError({std::string("environment variable ") + name, 0, 0}, std::string("'") + v + "' is not valid",
                     "an integer from " + std::to_string(low) + " to " + std::to_string(high));
  return n;
}

}  // namespace

std::optional<Rendezvous> rendezvous_from_environment() {
  if (!variable("WORLD_SIZE")) return std::nullopt;
  Rendezvous r;
  r.world_size = static_cast<int>(number("WORLD_SIZE", 1, 4096));
  r.rank = static_cast<int>(number("RANK", 0, r.world_size - 1));
  r.local_rank = static_cast<int>(number("LOCAL_RANK", 0, r.world_size - 1, r.rank));
  r.master_port = static_cast<int>(number("MASTER_PORT", 1, 65535));
  const char* addr = variable("MASTER_ADDR");
  if (!addr)
    throw InputError({"environment variable MASTER_ADDR", 0, 0}, "is not set, but WORLD_SIZE is",
                     "the host name or address of rank 0");
  r.master_addr = addr;
  r.timeout_seconds = rank_timeout_from_environment();
  return r;
}

double rank_timeout_from_environment() { return static_cast<double>(number("RARL_DIST_TIMEOUT", 1, 86400, 30)); }

}  // namespace rarl
