#pragma once
// The rules of the shared-state assembly game (docs/assembly-model.md), written once.
// AssemblyGame (one episode) and AssemblyVecGame (N games in flat buffers) both step through
// these functions, so a batch is N single games by construction. Nothing here allocates.
//
// A step is one decision instant: the agents marked in `deciding` act, then, once no agent is
// free any more, time advances to the next instant at which one is. Under alternating turns,
// when both are free the human decides in one step and the robot, on the state the human left,
// in the next one, at the same instant; under simultaneous turns both decide in one step.
#include <cstdint>
#include <string>

#include "kinds/assembly/assembly_layout.hpp"

namespace rarl {

// What an agent is doing. `op` is -1 while it is free or waiting.
enum class Work : uint8_t { free, start, mistake, rework, hold, wait };
std::string_view name_of(Work w);

struct AgentWork {
  Work work = Work::free;
  OpIndex op = -1;
  int32_t remaining = 0;  // time units until it ends
  int32_t length = 0;     // its whole length
  int32_t since = 0;      // the instant it began
};

struct AssemblyEpisode {
  AgentWork agent[kNumAgents];
  int32_t t = 0;
  int32_t steps = 0;
  int32_t mistakes_left = 0;
  int32_t delay_left = 0;
  int32_t done_count = 0;
  OpIndex held = -1;        // a hold ended at this instant: the human may not start this now
  uint8_t deciding = 0;     // bit index_of(agent) set: the agent acts in the next step
  bool human_open = false;  // correct work or a rework is open to the human at this instant
  bool terminated = false;
  bool truncated = false;
  double returns[kNumAgents] = {0, 0};
  // Per agent, the longest path to the end among the operations open to it (-1: none), which
  // its observation's kOpLongestOpen marks: kept so that a step rewrites the marks only when it changes.
  int32_t longest_open[kNumAgents] = {-1, -1};

  bool over() const { return terminated || truncated; }
  bool decides(Agent a) const { return (deciding >> index_of(a)) & 1u; }
  bool free(Agent a) const { return agent[index_of(a)].work == Work::free; }
  // The units an `await` of the robot's would wait: the human's work left less one (<= 0: none).
  int32_t await_length() const {
    const AgentWork& h = agent[index_of(Agent::human)];
    return h.work == Work::start || h.work == Work::mistake || h.work == Work::rework ? h.remaining - 1 : 0;
  }
};

// Why the rules refuse an action; `none` when they allow it.
enum class Refusal : uint8_t {
  none,
  not_deciding,       // the agent is busy, or it is the other's turn
  no_such_operation,
  not_todo,           // start or hold of an operation that is done, defective or being worked on
  cannot_do,          // the agent has no duration for the operation
  predecessors_open,  // a robot start before every predecessor is done
  no_mistakes_left,   // a human start out of order with k = 0
  held,               // the robot holds the part
  not_defective,      // rework of an operation that is not defective
  hold_not_allowed,   // rules.robot_hold is false
  human_cannot_hold,
  must_work,          // a human wait while correct work is open and d = 0
  human_cannot_await,
  nothing_to_await,   // an await while the human is not at work that ends after the next instant
};

enum class AssemblyEvent : uint8_t { start, mistake, finish, defective, rework, hold, wait, delay };
std::string_view name_of(AssemblyEvent e);

// One line of what happened, as `rarl rollout` prints it: an action applied, or work ending.
struct AssemblyRecord {
  int32_t t = 0;
  Agent agent = Agent::robot;
  AssemblyEvent event = AssemblyEvent::wait;
  AssemblyAction action;  // the action given; for finish and defective, the work that ended
  bool conflict = false;  // simultaneous turns: the human's action lost to the robot's, a wait
  int32_t mistakes_left = 0, delay_left = 0;  // the human's budgets after it
  double reward = 0;      // for actions: the agent's reward in this step; 0 for work ending
};

struct AssemblyStepOutcome {
  AssemblyRecord records[4];  // at most two actions and two endings per step, in order
  int count = 0;
  bool acted[kNumAgents] = {false, false};
  double reward[kNumAgents] = {0, 0};
  int32_t elapsed = 0;  // time units the step advanced
  bool terminated = false;
  bool truncated = false;
};

// The per-game buffers the rules read and write. An observation or mask pointer may be null
// when the caller does not want it; status and missing must not.
struct AssemblyBuffers {
  uint8_t* status;                 // [n] OpStatus
  int16_t* missing;                // [n] predecessors not done yet
  float* observation[kNumAgents];  // [obs_size] each
  uint8_t* mask[kNumAgents];       // [num_actions] each: 1 = legal now
};

void reset_assembly(const AssemblyLayout& layout, AssemblyEpisode& ep, const AssemblyBuffers& buffers);

// Who decides, the observations and the masks of a state set from outside the game (the exact
// solver asking a learned policy what it would do there), all written from scratch.
void observe_assembly(const AssemblyLayout& layout, AssemblyEpisode& ep, const AssemblyBuffers& buffers);

// The operation statuses and missing-predecessor counts of one game, read-only.
struct AssemblyView {
  const uint8_t* status;
  const int16_t* missing;
};

// What the rules say of `agent` taking `action` now. O(1).
Refusal refusal_of(const AssemblyLayout& layout, const AssemblyEpisode& ep, AssemblyView view, Agent agent,
                   AssemblyAction action);
// The shield, which every robot policy plays under (training, evaluation, the service, Python):
// at a robot decision where nothing is under way (the human free or waiting) and no correct
// work or rework is open to the human, a robot `wait` or `hold` leaves the assembly as it was,
// one unit later. A policy of the state (no clock) that does it once does it for ever against
// a human who waits, so the robot's mask leaves these out: every hold, and the wait too when the
// robot has a start or a rework (else waiting is how a held part reaches the human). The rules
// still allow them (refusal_of); the shield removes only moves no robust robot needs: T_rob is
// unchanged under it (tested against the exact programme on random tasks), and with it no
// policy can keep the assembly from finishing (README, "A robot that never stalls").
bool robot_stalls(const AssemblyLayout& layout, const AssemblyEpisode& ep, AssemblyView view, AssemblyAction action);

// The refusal in words, for messages: "the robot cannot start 'gear' before its predecessors ...".
std::string explain(Refusal r, const AssemblyLayout& layout, const AssemblyEpisode& ep, AssemblyView view, Agent agent,
                    AssemblyAction action);

// Plays one step. actions[agent] (an action index) is ignored for agents that do not decide.
// Preconditions: !ep.over() and every deciding agent's action is allowed (a std::logic_error
// otherwise: the caller's bug).
void step_assembly(const AssemblyLayout& layout, AssemblyEpisode& ep, const AssemblyBuffers& buffers,
                   const int32_t actions[kNumAgents], AssemblyStepOutcome& out);

}  // namespace rarl
