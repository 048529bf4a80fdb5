#pragma once
// Thread count of the sparse Cholesky (CHOLMOD) during one solve.
//
// SuiteSparse 5's CHOLMOD runs the assembly loops of its supernodal factorisation in OpenMP
// regions with a compile-time `num_threads(4)`, whatever OMP_NUM_THREADS says. On this 2-core
// machine that is 4 threads on 2 cores; each of the ~800 regions per factorisation ends in a
// barrier, so the sleeping threads cost futex calls and context switches (sphere2500: 24 600
// context switches, wall well above CPU time under load). While this scope lives, the calling
// thread's OpenMP ICVs are dyn-var = true and nthreads-var = `threads`, which lets libgomp cap
// those regions at `threads` (and below it when the machine is loaded). The regions scatter
// into disjoint rows, so the factor does not depend on the count. The previous ICVs are
// restored on exit.
namespace slam {

class ScopedSolverThreads {
 public:
  explicit ScopedSolverThreads(int threads);
  ~ScopedSolverThreads();
  ScopedSolverThreads(const ScopedSolverThreads&) = delete;
  ScopedSolverThreads& operator=(const ScopedSolverThreads&) = delete;

 private:
  int saved_max_threads_;
  int saved_dynamic_;
};

}  // namespace slam
