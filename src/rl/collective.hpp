#pragma once
// The ranks of one data-parallel training run (DD-PPO, Wijmans et al. 2020): every rank steps
// its own games and computes gradients on its own rollout; what must agree (gradients, the
// input statistics, a fingerprint of the parameters) is reduced over all of them. The maths is
// PyTorch's own distributed engine, c10d with Gloo over TCP, inside the learner plugin; the
// rendezvous is torchrun's: MASTER_ADDR, MASTER_PORT, WORLD_SIZE, RANK, LOCAL_RANK.
#include <memory>
#include <optional>
#include <string>

#include "core/collective.hpp"

namespace rarl {

struct Rendezvous {
  std::string master_addr = "127.0.0.1";
  int master_port = 29500;
  int world_size = 1;
  int rank = 0;
  int local_rank = 0;
  double timeout_seconds = 30;  // a rank that does not answer within it is lost (RARL_DIST_TIMEOUT)
};

// The rendezvous the environment sets, as torchrun sets it; nullopt when WORLD_SIZE is unset.
// InputError naming the variable when one is missing or out of range.
std::optional<Rendezvous> rendezvous_from_environment();
// RARL_DIST_TIMEOUT, seconds (default 30; InputError when not a number from 1 to 86400).
double rank_timeout_from_environment();

// Joins the other ranks (blocks until all of them have, or the timeout: RanksLost). Loads the
// learner plugin.
std::unique_ptr<Collective> join_ranks(const Rendezvous& r);

}  // namespace rarl
