#include "eval/statistics.h"

#include <algorithm>
#include <cmath>

#include "vilivo/core/error.h"

namespace vilivo::eval {

ErrorStatistics computeStatistics(std::vector<double> samples) {
  ErrorStatistics s;
  const std::size_t n = samples.size();
  s.num_samples = n;
  if (n == 0) return s;
  double sum = 0.0, sum_sq = 0.0;
  for (double v : samples) {
    sum += v;
    sum_sq += v * v;
  }
  s.mean = sum / n;
  s.rmse = std::sqrt(sum_sq / n);
  double var = 0.0;
  for (double v : samples) var += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(var / n);
  std::sort(samples.begin(), samples.end());
  s.min = samples.front();
  s.max = samples.back();
  s.median = n % 2 == 1 ? samples[n / 2] : 0.5 * (samples[n / 2 - 1] + samples[n / 2]);
  return s;
}

double percentile(std::vector<double> samples, double q) {
  VILIVO_CHECK(!samples.empty() && q >= 0.0 && q <= 1.0);
  const double rank = std::ceil(q * static_cast<double>(samples.size()));
  const size_t k = rank < 1.0 ? 0 : static_cast<size_t>(rank) - 1;
  std::nth_element(samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(k), samples.end());
  return samples[k];
}

}  // namespace vilivo::eval
