#include "eval/statistics.h"

#include <algorithm>
#include <cmath>

#include "eval/eval_error.h"

namespace ealio::eval {

ErrorStats ComputeStats(const std::vector<double>& errors) {
  if (errors.empty()) {
    throw EvalError(EvalErrorCode::kEmptyTrajectory, "error statistics of an empty sequence");
  }
  ErrorStats s;
  s.count = errors.size();
  const double n = static_cast<double>(s.count);
  s.min = errors.front();
  s.max = errors.front();
  double sum = 0.0;
  for (const double e : errors) {
    if (!std::isfinite(e)) {
      throw EvalError(EvalErrorCode::kBadPose, "error statistics: a non-finite error value");
    }
    sum += e;
    s.sse += e * e;
    s.min = std::min(s.min, e);
    s.max = std::max(s.max, e);
  }
  s.mean = sum / n;
  s.rmse = std::sqrt(s.sse / n);
  // Two-pass variance about the mean, as numpy does, rather than E[e^2] - mean^2, which
  // cancels catastrophically when the spread is small against the mean.
  double var = 0.0;
  for (const double e : errors) var += (e - s.mean) * (e - s.mean);
  s.std = std::sqrt(var / n);

  std::vector<double> sorted = errors;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t mid = s.count / 2;
  s.median = (s.count % 2 == 1) ? sorted[mid] : 0.5 * (sorted[mid - 1] + sorted[mid]);
  return s;
}

}  // namespace ealio::eval
