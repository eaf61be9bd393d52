// Helpers the solver benchmarks share: comma lists, the thread's CPU time, summary statistics.
#pragma once

#include <algorithm>
#include <ctime>
#include <sstream>
#include <string>
#include <vector>

#include "spatialcot/solvers/placement.h"

namespace spatialcot::bench {

/// The items of `s` between `sep`.
inline std::vector<std::string> Split(const std::string& s, char sep = ',') {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep)) out.push_back(item);
  return out;
}

/// CPU time of this thread, ms (the machine is shared: wall time would measure the load).
inline double CpuMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

/// The q-quantile of `v` (nearest rank); 0 for an empty `v`.
inline double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
}

/// The mean of `v`; 0 for an empty `v`.
inline double Mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / v.size();
}

/// The mean distance of the movable objects' `poses` from their candidates, metres.
inline double MeanMoved(const solvers::PlacementProblem& problem, const std::vector<Pose2>& poses) {
  double sum = 0.0;
  int n = 0;
  for (size_t k = 0; k < problem.objects.size(); ++k) {
    if (!problem.objects[k].movable) continue;
    sum += (poses[k].p() - problem.objects[k].candidate_pose.p()).norm();
    ++n;
  }
  return n > 0 ? sum / n : 0.0;
}

}  // namespace spatialcot::bench
