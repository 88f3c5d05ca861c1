// Summary statistics of a set of error samples, as rpg_trajectory_evaluation reports them
// (results_writer.compute_statistics): rmse, mean, median, population standard deviation, min, max
// and the number of samples.
#pragma once

#include <cstddef>
#include <vector>

namespace vilivo::eval {

struct ErrorStatistics {
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double std = 0.0;  // population standard deviation (divides by n), as numpy's default
  double min = 0.0;
  double max = 0.0;
  std::size_t num_samples = 0;
};

// Statistics of `samples`. With no samples every field is 0 and num_samples is 0; callers state
// that case as a warning rather than reporting zeros as a result.
ErrorStatistics computeStatistics(std::vector<double> samples);

// The q-quantile of `samples` by nearest rank: the smallest sample that at least a share q of the
// samples do not exceed (q = 0.5 the lower median, 0.99 the p99, 1 the maximum, 0 the minimum).
// Needs samples and 0 <= q <= 1 (VILIVO_CHECK).
double percentile(std::vector<double> samples, double q);

}  // namespace vilivo::eval
