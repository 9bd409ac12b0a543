#pragma once
// What a graph policy reads of an assembly task beyond the observation (train.network: graph):
// per operation what a scheduler would want and that does not change within an episode, and
// the precedence arcs. Times are shares of the task's critical path and work shares of its
// total work, so products of other sizes and time scales read alike.
#include "core/observation_shape.hpp"
#include "kinds/assembly/assembly_task.hpp"

namespace rarl {

enum StaticOpFeature : int {
  kStaticRobotTime = 0, kStaticHumanTime,      // each agent's duration (0: it cannot)
  kStaticRobotRework, kStaticHumanRework,      // each agent's rework time (0: it cannot)
  kStaticRobotCan, kStaticHumanCan,
  kStaticTail,         // the longest path from its start to the end (faster agents' times)
  kStaticHead,         // the longest path before it
  kStaticSuccessorWork,   // its direct successors' work, of the total
  kStaticDescendantWork,  // all its descendants' work, of the total
  kStaticOpFeatures
};

// One product, or several padded to the largest (the observation layout of a batch of them).
GraphInput assembly_graph_input(const AssemblyTask& task);
GraphInput assembly_graph_input(const std::vector<const AssemblyTask*>& products);

}  // namespace rarl
