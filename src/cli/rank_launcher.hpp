#pragma once
// `rarl train --nproc N`: this same command started N times on this machine, one rank each,
// with the rendezvous torchrun would set (rl/collective.hpp) on a free loopback port.
#include <string>
#include <vector>

namespace rarl::cli {

// Runs the ranks to the end. `arguments`: the command line every rank gets (this one's without
// --nproc). Returns 0 when every rank succeeded; otherwise says which rank failed first and
// how, stops the others if they have not stopped within `grace_seconds`, and returns that
// rank's exit code (4 when a signal ended it).
int launch_ranks(int nproc, const std::vector<std::string>& arguments, double grace_seconds);

// This process's command line without --nproc and its value: what every rank runs. InputError
// when WORLD_SIZE is set (--nproc inside a rank of a run started elsewhere).
std::vector<std::string> command_line_of_a_rank();

}  // namespace rarl::cli
