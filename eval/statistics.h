// Summary statistics of an error sequence, defined exactly as evo's
// PE.get_all_statistics() so that our numbers compare with published evo tables.
#pragma once

#include <cstddef>
#include <vector>

namespace ealio::eval {

struct ErrorStats {
  std::size_t count = 0;
  double rmse = 0.0;    // sqrt(sum(e^2) / n)
  double mean = 0.0;    // sum(e) / n
  double median = 0.0;  // numpy.median: the mean of the two middle values when n is even
  double std = 0.0;     // population standard deviation (numpy.std, ddof = 0)
  double min = 0.0;
  double max = 0.0;
  double sse = 0.0;  // sum(e^2)
};

// Throws EvalError(kEmptyTrajectory) on an empty sequence and kBadPose on a non-finite value.
ErrorStats ComputeStats(const std::vector<double>& errors);

}  // namespace ealio::eval
