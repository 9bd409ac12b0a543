#pragma once
// The two agents of every kind of task, the robot and the human, and how they take turns.
// Batched buffers index agents by slot, robot first; PerAgent holds one value for each, as task
// files write it: {robot: ..., human: ...}.
#include <cstdint>
#include <optional>
#include <string_view>

namespace rarl {

enum class Agent : uint8_t { robot = 0, human = 1 };
inline constexpr int kNumAgents = 2;
inline constexpr Agent kAgents[kNumAgents] = {Agent::robot, Agent::human};

constexpr int index_of(Agent a) { return static_cast<int>(a); }
constexpr Agent other(Agent a) { return a == Agent::robot ? Agent::human : Agent::robot; }
std::string_view name_of(Agent a);
std::optional<Agent> agent_named(std::string_view name);  // "robot" or "human"; empty otherwise

template <class T>
struct PerAgent {
  T robot{};
  T human{};
  T& operator[](Agent a) { return a == Agent::robot ? robot : human; }
  const T& operator[](Agent a) const { return a == Agent::robot ? robot : human; }
  bool operator==(const PerAgent&) const = default;
};

// Whether the agents act one after the other or at the same time (each kind says what a turn is).
enum class Turns : uint8_t { alternating, simultaneous };
std::string_view name_of(Turns v);

}  // namespace rarl
