#pragma once
// What a policy network reads: one observation as channels x rows x cols floats (a kind whose
// observation is a flat vector has rows = cols = 1), and which of its entries can vary.
#include <cstdint>
#include <vector>

namespace rarl {

struct ObservationShape {
  int channels, rows, cols;
  // The observation entries that can differ between states (empty: all of them). With input
  // normalisation the others always reach the network as 0, so the MLP's first layer reads the
  // varying ones alone: the same function, with a fraction of the arithmetic.
  std::vector<int32_t> varying = {};
  int size() const { return channels * rows * cols; }
};

}  // namespace rarl
