#include "posegraph/solver_threads.hpp"

#include <omp.h>

#include <algorithm>

namespace slam {

ScopedSolverThreads::ScopedSolverThreads(int threads)
    : saved_max_threads_(omp_get_max_threads()), saved_dynamic_(omp_get_dynamic()) {
  omp_set_dynamic(1);
  omp_set_num_threads(std::max(1, threads));
}

ScopedSolverThreads::~ScopedSolverThreads() {
  omp_set_num_threads(saved_max_threads_);
  omp_set_dynamic(saved_dynamic_);
}

}  // namespace slam
