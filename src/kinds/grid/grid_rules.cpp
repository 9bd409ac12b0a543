#include "kinds/grid/grid_rules.hpp"

#include <bit>

namespace rarl {
namespace {

inline bool test_bit(const uint64_t* bits, int cell) { return (bits[cell >> 6] >> (cell & 63)) & 1u; }
inline void set_bit(uint64_t* bits, int cell) { bits[cell >> 6] |= uint64_t{1} << (cell & 63); }

// One time step in progress: the pieces every rule needs, gathered so helpers stay short.
struct Step {
  const GridLayout& layout;
  GridEpisode& state;
  const GridBuffers& buffers;
  GridStepOutcome& out;
  bool collision_paid[kNumAgents] = {false, false};

  const GridRules& rules() const { return layout.task.rules; }
  const GridRewards& rewards() const { return layout.task.rewards; }

  // The observation marks of agent `a` standing on `cell`: its own self channel and the other
  // agent's other channel carry the same encoding.
  void mark(int a, int cell, float value) {
    if (float* own = buffers.observation[a]) own[kSelf * layout.cells + cell] = value;
    if (float* seen = buffers.observation[1 - a]) seen[kOther * layout.cells + cell] = value;
  }

  void pay_collision(Agent mover) {
    out.agent[index_of(mover)].events |= kCollision;
    if (rules().collision_reward_to == CollisionRewardTo::mover) {
      out.agent[index_of(mover)].reward += rewards().collision[mover];
      return;
    }
    // `both`: whoever moved, each agent gets its collision reward, at most once per time step.
    for (Agent a : kAgents) {
      const int i = index_of(a);
      if (collision_paid[i]) continue;
      collision_paid[i] = true;
      out.agent[i].events |= kCollision;
      out.agent[i].reward += rewards().collision[a];
    }
  }

  // An admissible move of agent `who` into the free cell `to`.
  void enter(Agent who, int to) {
    const int a = index_of(who);
    GridRecord& rec = out.agent[a];
    AgentState& agent = state.agent[a];
    const bool seen_by_self = test_bit(buffers.visited[a], to);
    const bool explored = seen_by_self || (rules().explored_by == ExploredBy::any && layout.present[1 - a] &&
                                           test_bit(buffers.visited[1 - a], to));
    rec.events |= kMove;
    rec.reward += rewards().move[who];
    if (explored) {
      rec.events |= kExplored;
      rec.reward += rewards().explored[who];
    }
    if (layout.is_terminal[to]) {
      agent.last_terminal = layout.task.state_at(to);
      if (!seen_by_self) {  // a terminal pays once per episode: on the first entry
        rec.events |= kTerminal;
        rec.terminal = agent.last_terminal;
        rec.reward += layout.terminal_reward[a * layout.cells + to];
      }
    }
    set_bit(buffers.visited[a], to);
    mark(a, agent.cell, kPathMark);
    mark(a, to, kCurrentMark);
    agent.cell = static_cast<int16_t>(to);
    rec.to = agent.cell;
    if (layout.ends_agent[to]) {
      // Done: the agent leaves the grid, freeing its cell; its path stays in the observations.
      rec.events |= kDone;
      agent.done = true;
      agent.active = false;
      mark(a, to, kPathMark);
      agent.cell = -1;
    }
  }

  // Starts agent `a`'s record; returns the cell it tries to enter, or -1 (wait or illegal).
  int begin_action(Agent who, GridAction action) {
    const int a = index_of(who);
    GridRecord& rec = out.agent[a];
    rec.acted = true;
    rec.action = action;
    rec.from = rec.to = state.agent[a].cell;
    if (action == GridAction::wait) {
      rec.events |= kIdle;
      rec.reward += rewards().idle[who];
      return -1;
    }
    const int target = layout.move_target[state.agent[a].cell * kGridMoves + static_cast<int>(action)];
    if (target < 0) {
      rec.events |= kIllegal;
      rec.reward += rewards().illegal[who];
    }
    return target;
  }

  bool episode_complete() const {
    bool any = false, all = true;
    for (int a = 0; a < kNumAgents; ++a) {
      if (!layout.present[a]) continue;
      any |= state.agent[a].done;
      all &= state.agent[a].done;
    }
    return rules().episode_ends_when == EpisodeEndsWhen::any_done ? any : all;
  }

  // Alternating turns: the human acts, then the robot acts on the state the human produced.
  void play_alternating(const GridAction actions[kNumAgents]) {
    for (Agent who : {Agent::human, Agent::robot}) {
      const int a = index_of(who);
      if (!state.agent[a].active) continue;
      const int target = begin_action(who, actions[a]);
      if (target >= 0) {
        const AgentState& o = state.agent[1 - a];
        if (o.active && o.cell == target)
          pay_collision(who);
        else
          enter(who, target);
      }
      if (episode_complete()) break;  // under any_done the robot may not get its turn
    }
  }

  // Simultaneous turns: both choose on the same state and the moves resolve together.
  void play_simultaneous(const GridAction actions[kNumAgents]) {
    int target[kNumAgents] = {-1, -1};
    bool blocked[kNumAgents] = {false, false};
    for (Agent who : {Agent::human, Agent::robot})
      if (state.agent[index_of(who)].active) target[index_of(who)] = begin_action(who, actions[index_of(who)]);
    const int r = index_of(Agent::robot), h = index_of(Agent::human);
    const int cell_r = state.agent[r].cell, cell_h = state.agent[h].cell;
    if (target[r] >= 0 && target[h] >= 0 &&
        (target[r] == target[h] || (target[r] == cell_h && target[h] == cell_r)))
      blocked[r] = blocked[h] = true;  // both into one cell, or a swap: both stay
    for (int a : {h, r}) {
      const int o = 1 - a;
      // Into a cell its occupant does not leave. One it leaves this step is entered normally.
      if (target[a] >= 0 && !blocked[a] && state.agent[o].active && target[o] < 0 && target[a] == state.agent[o].cell)
        blocked[a] = true;
    }
    for (Agent who : {Agent::human, Agent::robot}) {
      const int a = index_of(who);
      if (target[a] < 0) continue;
      if (blocked[a])
        pay_collision(who);
    }
    for (Agent who : {Agent::human, Agent::robot}) {
      const int a = index_of(who);
      if (target[a] >= 0 && !blocked[a]) enter(who, target[a]);
    }
  }

  void finish() {
    ++state.time_step;
    state.terminated = episode_complete();
    state.truncated = !state.terminated && state.time_step >= rules().max_steps;
    out.terminated = state.terminated;
    out.truncated = state.truncated;

    GridRecord& robot = out.agent[index_of(Agent::robot)];
    GridRecord& human = out.agent[index_of(Agent::human)];
    // Adversarial shaping (paper 3.2): r_robot - f * r_human of the same time step. A done or
    // absent human has reward 0 here, so the robot's shaped reward is then its own.
    const double f = layout.mode == GridMode::multi ? rules().robot_minus_human_fraction : 0.0;
    robot.shaped_reward = robot.acted ? robot.reward - f * human.reward : 0.0;
    human.shaped_reward = human.reward;

    // Each record carries the status right after its own action: under alternating turns the
    // human's record comes before the robot's action, so only the last record of the step
    // can carry the step's ending.
    const bool human_first_of_two = rules().turns == Turns::alternating && robot.acted && human.acted;
    for (GridRecord* rec : {&robot, &human}) {
      if (!rec->acted) continue;
      const bool last = !(rec == &human && human_first_of_two);
      rec->terminated = last && state.terminated;
      rec->truncated = last && state.truncated;
    }
    for (int a = 0; a < kNumAgents; ++a) {
      state.returns[a] += out.agent[a].reward;
      state.shaped_returns[a] += out.agent[a].shaped_reward;
    }
  }
};

}  // namespace

void reset_grid(const GridLayout& layout, GridEpisode& state, const GridBuffers& buffers, const int* starts) {
  for (int a = 0; a < kNumAgents; ++a) {
    if (!layout.present[a]) continue;
    uint64_t* bits = buffers.visited[a];
    float* own = buffers.observation[a];
    float* seen = buffers.observation[1 - a];
    for (int w = 0; w < layout.visited_words; ++w) {
      for (uint64_t word = bits[w]; word != 0; word &= word - 1) {
        const int cell = w * 64 + std::countr_zero(word);
        if (own) own[kSelf * layout.cells + cell] = 0.0f;
        if (seen) seen[kOther * layout.cells + cell] = 0.0f;
      }
      bits[w] = 0;
    }
  }
  state = GridEpisode{};
  for (int a = 0; a < kNumAgents; ++a) {
    if (!layout.present[a]) continue;
    const int cell = starts ? starts[a] : layout.start_cell[a];
    state.agent[a].cell = static_cast<int16_t>(cell);
    state.agent[a].active = true;
    set_bit(buffers.visited[a], cell);  // a start is part of its agent's path from time step 0
    if (float* own = buffers.observation[a]) own[kSelf * layout.cells + cell] = kCurrentMark;
    if (float* seen = buffers.observation[1 - a]) seen[kOther * layout.cells + cell] = kCurrentMark;
  }
}

void step_grid(const GridLayout& layout, GridEpisode& state, const GridBuffers& buffers,
                  const GridAction actions[kNumAgents], GridStepOutcome& out) {
  out = GridStepOutcome{};
  Step step{layout, state, buffers, out};
  if (layout.task.rules.turns == Turns::alternating)
    step.play_alternating(actions);
  else
    step.play_simultaneous(actions);
  step.finish();
}

std::vector<std::string> event_names(const GridRecord& rec) {
  std::vector<std::string> e;
  if (rec.events & kIllegal) e.push_back("illegal");
  if (rec.events & kIdle) e.push_back("idle");
  if (rec.events & kMove) e.push_back("move");
  if (rec.events & kExplored) e.push_back("explored");
  if (rec.events & kCollision) e.push_back("collision");
  if (rec.events & kTerminal) e.push_back("terminal:" + std::to_string(rec.terminal));
  if (rec.events & kDone) e.push_back("done");
  return e;
}

}  // namespace rarl
