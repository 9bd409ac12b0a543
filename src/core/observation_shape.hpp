#pragma once
// What a policy network reads: one observation as channels x rows x cols floats (a kind whose
// observation is a flat vector has rows = cols = 1), and which of its entries can vary.
#include <cstdint>
#include <memory>
#include <vector>

namespace rarl {

// A task whose observation is a graph's (train.network: graph): `nodes` rows of
// `node_features` floats, then `global_features`, as the observation lays them out, plus what
// does not change within an episode: per node `static_features` floats and the arcs. A
// network over it has weights shared across nodes, so it reads a task of any size.
// A batch of several products (training across products) pads each to `nodes` rows (the largest
// one's); its observations then end with one more float, the product's index here.
struct GraphProduct {
  int nodes = 0;                  // its own; rows past it are padding
  std::vector<float> statics;     // [GraphInput::nodes][static_features], zero past `nodes`
  std::vector<int64_t> from, to;  // arcs: from precedes to
};
struct GraphInput {
  int nodes = 0, node_features = 0, global_features = 0;
  int static_features = 0;
  int global_actions = 1;    // the actions of no node come first (a wait, ...),
  int actions_per_node = 0;  // then actions_per_node blocks of `nodes`
  std::vector<GraphProduct> products;
  bool indexed() const { return products.size() > 1; }  // observations end with the product's index
};

struct ObservationShape {
  int channels, rows, cols;
  // The observation entries that can differ between states (empty: all of them). With input
  // normalisation the others always reach the network as 0, so the MLP's first layer reads the
  // varying ones alone: the same function, with a fraction of the arithmetic.
  std::vector<int32_t> varying = {};
  std::shared_ptr<const GraphInput> graph = nullptr;  // set for train.network: graph
  int size() const { return channels * rows * cols; }
};

}  // namespace rarl
