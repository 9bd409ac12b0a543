// The running input statistics of observation normalisation (rl/input_moments.hpp): merged
// batch after batch, or pooled over ranks and merged once, they are the mean and variance of
// every observation seen, and an input that never varies keeps a variance under the network's
// "never varied" threshold (1e-6) even at task times in the thousands.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "rl/input_moments.hpp"

namespace rarl {
namespace {

constexpr size_t kSize = 4;  // a small input, a large one, a constant one, a constant large one

std::vector<float> batch_of(std::mt19937& rng, int n) {
  std::normal_distribution<float> small(0.3f, 0.2f), large(2500.0f, 400.0f);
  std::vector<float> x;
  for (int i = 0; i < n; ++i) x.insert(x.end(), {small(rng), large(rng), 0.7f, 1234.567f});
  return x;
}

struct Direct {
  double mean[kSize], var[kSize];
};

// Two passes over every observation, in long double.
Direct direct(const std::vector<float>& all) {
  Direct d{};
  const size_t n = all.size() / kSize;
  for (size_t c = 0; c < kSize; ++c) {
    long double s = 0, q = 0;
    for (size_t i = 0; i < n; ++i) s += all[i * kSize + c];
    const long double mean = s / n;
    for (size_t i = 0; i < n; ++i) q += (all[i * kSize + c] - mean) * (all[i * kSize + c] - mean);
    d.mean[c] = static_cast<double>(mean), d.var[c] = static_cast<double>(q / n);
  }
  return d;
}

void expect_moments(const Direct& d, const std::vector<float>& mean, const std::vector<float>& var) {
  for (size_t c = 0; c < kSize; ++c) {
    EXPECT_NEAR(mean[c], d.mean[c], 1e-6 * std::max(1.0, std::abs(d.mean[c]))) << c;
    EXPECT_NEAR(var[c], d.var[c], 1e-5 * std::max(1e-3, d.var[c])) << c;
  }
  EXPECT_LT(var[2], 1e-6);
  EXPECT_LT(var[3], 1e-6);
  EXPECT_GT(var[1], 1e5);
}

TEST(InputMoments, MergedBatchAfterBatchTheyAreThoseOfEveryObservation) {
  std::mt19937 rng(7);
  std::vector<float> mean(kSize, 0.0f), var(kSize, 1.0f), all;  // as the network starts them
  double count = 0;
  for (int n : {32, 1, 7, 32, 500, 3}) {
    const std::vector<float> x = batch_of(rng, n);
    all.insert(all.end(), x.begin(), x.end());
    std::vector<double> sums(kSize, 0.0), squares(kSize, 0.0);
    add_moments(x, n, sums, squares);
    moments_of(n, sums, squares);
    merge_moments(count, mean, var, n, sums, squares);
  }
  EXPECT_EQ(count, 575);
  expect_moments(direct(all), mean, var);
}

TEST(InputMoments, PooledOverRanksAndMergedOnceTheyAreTheSame) {
  std::mt19937 rng(11);
  std::vector<float> mean(kSize, 0.0f), var(kSize, 1.0f), all;
  double count = 0;
  for (int update = 0; update < 3; ++update) {
    std::vector<double> sums(kSize, 0.0), squares(kSize, 0.0);  // both ranks' steps, summed
    double n = 0;
    for (int step = 0; step < 4; ++step) {
      const std::vector<float> x = batch_of(rng, 16 + step);
      all.insert(all.end(), x.begin(), x.end());
      add_moments(x, 16 + step, sums, squares);
      n += 16 + step;
    }
    moments_of(n, sums, squares);
    merge_moments(count, mean, var, n, sums, squares);
  }
  expect_moments(direct(all), mean, var);
}

}  // namespace
}  // namespace rarl
