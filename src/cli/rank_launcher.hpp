#pragma once
// A command as one rank of a data-parallel run (`rarl train`, `rarl reproduce`): `--nproc N`
// starts this same command N times on this machine, one rank each, with the rendezvous torchrun
// would set (rl/collective.hpp) on a free loopback port; each of them joins the others.
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/collective.hpp"

namespace rarl::cli {

// Runs the ranks to the end. `arguments`: the command line every rank gets (this one's without
// --nproc). Returns 0 when every rank succeeded; otherwise says which rank failed first and
// how, stops the others if they have not stopped within their timeout (RARL_DIST_TIMEOUT) and
// 5 s more, and returns that rank's exit code (4 when a signal ended it).
int launch_ranks(int nproc, const std::vector<std::string>& arguments);

// `body` as one rank of the run torchrun's variables describe (null: they are unset, it runs
// alone). Another rank lost is `error: WHAT`, then `after_loss` when given, and exit code 4.
int run_as_a_rank(const std::function<int(Collective*)>& body, std::string_view after_loss = {});

// This process's command line without --nproc and its value: what every rank runs. InputError
// when WORLD_SIZE is set (--nproc inside a rank of a run started elsewhere).
std::vector<std::string> command_line_of_a_rank();

}  // namespace rarl::cli
