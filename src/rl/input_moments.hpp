#pragma once
// The running input statistics of observation normalisation in plain loops: every rollout step
// merges a batch into them, where torch's mean and var over the batch dimension (a scalar
// Welford loop with a division per float, and a dozen dispatched operations on a few hundred
// floats) took a tenth of the grid's training time. Sums in double, so a constant input of
// any size keeps a variance of (about) 0 and stays "never varied".
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>

namespace rarl {

// Each input's sum and sum of squares over n observations of sums.size() floats, row after
// row, added to `sums` and `squares`.
inline void add_moments(std::span<const float> observations, int64_t n, std::span<double> sums, std::span<double> squares) {
  const size_t size = sums.size();
  for (int64_t i = 0; i < n; ++i) {
    const float* x = observations.data() + static_cast<size_t>(i) * size;
    for (size_t c = 0; c < size; ++c) sums[c] += x[c], squares[c] += static_cast<double>(x[c]) * x[c];
  }
}

// The means and population variances of n observations from their sums and sums of squares,
// in place.
inline void moments_of(double n, std::span<double> sums, std::span<double> squares) {
  for (size_t c = 0; c < sums.size(); ++c) {
    sums[c] /= n;
    squares[c] = std::max(0.0, squares[c] / n - sums[c] * sums[c]);
  }
}

// Running means and variances of `count` observations merged with n more of these moments
// (Chan, Golub and LeVeque's pairwise update), each entry computed in double.
inline void merge_moments(double& count, std::span<float> mean, std::span<float> var, double n, std::span<const double> batch_mean,
                          std::span<const double> batch_var) {
  const double m = count, total = m + n;
  for (size_t c = 0; c < mean.size(); ++c) {
    const double delta = batch_mean[c] - mean[c];
    mean[c] = static_cast<float>(mean[c] + delta * (n / total));
    var[c] = static_cast<float>((var[c] * m + batch_var[c] * n + delta * delta * (m * n / total)) / total);
  }
  count = total;
}

}  // namespace rarl
