// The times a job reports: a stage's seconds, and the bands' over the ranks. Built only with MPI.
#pragma once

#include <chrono>
#include <string>
#include <vector>

namespace phongcl {

double seconds_since(std::chrono::steady_clock::time_point start);

// "; bands rendered in 0.41 s at the slowest rank, 0.38 s on average": how evenly the cost
// prediction split the work (the slowest rank sets the job's time).
std::string band_times(const std::vector<double>& times);

double mean_of(const std::vector<double>& values);

}  // namespace phongcl
