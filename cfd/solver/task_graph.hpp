#pragma once
//! \file cfd/solver/task_graph.hpp
//! The pieces of a time step that may run side by side, on up to two threads (OpenMP): tasks
//! with dependencies, each run once, by whichever thread is free first. A free thread takes the
//! ready task with the longest estimated path to the end of the graph (its own cost plus its
//! dependents' longest chain: list scheduling by "bottom level"), from costs the caller gives,
//! typically seconds() of the last run of the same graph; without costs, the first one ready
//! in the order added. A task marked `caller_only` runs on the calling thread only: the ones
//! that call hypre, whose MPI is initialised FUNNELED.
//!
//! The tasks must write disjoint data, and each must read only what its dependencies wrote
//! (and what was there before run()); then what they compute does not depend on which thread
//! ran them, nor on the thread count. A task that throws leaves the tasks that depend on it
//! (directly or not) unrun; run() rethrows, after all others have finished, the exception of
//! the earliest task (in the order added) that threw, the one that running them in that order
//! on one thread would have thrown. On one thread (`two` false, OpenMP giving one, or no OpenMP)
//! they run in that order and the first exception ends the run.

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <exception>
#include <functional>
#include <initializer_list>
#include <stdexcept>
#include <thread>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace hsgsim::cfd {

class TaskGraph {
 public:
  //! The wall time [s] of each task in the last run (0: not run).
  [[nodiscard]] const std::vector<double>& seconds() const { return seconds_; }

  //! Adds a task that runs after the tasks `after` (earlier ids) have run; returns its id.
  int add(std::function<void()> work, std::initializer_list<int> after = {}, bool caller_only = false) {
    const int id = static_cast<int>(tasks_.size());
    for (int d : after)
      if (d < 0 || d >= id) throw std::invalid_argument("task graph: a task may depend only on tasks added before it");
    tasks_.push_back(Task{std::move(work), std::vector<int>(after), caller_only});
    return id;
  }

  //! Runs every task once, on two threads when `two` (and OpenMP gives two), else in the order
  //! added. `cost`: an estimate per task (any unit; empty: none), the order in which a free
  //! thread looks at the ready tasks (above); it changes who runs what, never what is computed.
  void run(bool two, const std::vector<double>& cost = {}) {
    const std::size_t n = tasks_.size();
    if (!cost.empty() && cost.size() != n) throw std::invalid_argument("task graph: one cost per task, or none");
    seconds_.assign(n, 0.0);
    std::vector<std::atomic<int>> state(n);  // kPending, kRunning, kDone, kFailed (threw, or a dependency did)
    for (auto& s : state) s.store(kPending, std::memory_order_relaxed);
    std::vector<std::exception_ptr> error(n);
    bool in_order = true;  // one thread: `two` false, one task, no OpenMP, or OpenMP gave one
#ifdef _OPENMP
    if (two && n > 1) {
      // the order a free thread looks at the tasks: by bottom level (dependents come later in
      // the order added, so one pass from the end), ties in the order added
      std::vector<double> level(n, 0.0);
      for (std::size_t k = n; k-- > 0;) {
        level[k] += cost.empty() ? 0.0 : cost[k];
        for (int d : tasks_[k].after) level[static_cast<std::size_t>(d)] = std::max(level[static_cast<std::size_t>(d)], level[k]);
      }
      std::vector<std::size_t> order(n);
      for (std::size_t k = 0; k < n; ++k) order[k] = k;
      std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return level[a] > level[b]; });
#pragma omp parallel num_threads(2)
      {
        if (omp_get_num_threads() > 1) {
          if (omp_get_thread_num() == 0) in_order = false;  // (read after the region's barrier)
          work_through(order, state, error, omp_get_thread_num() == 0);
        }
      }
    }
#else
    (void)two;
#endif
    if (in_order) {
      for (std::size_t k = 0; k < n; ++k) timed(k);  // the first exception ends it
      return;
    }
    // the threads are joined: every task is done or failed
    for (std::size_t k = 0; k < n; ++k)
      if (error[k]) std::rethrow_exception(error[k]);
  }

 private:
  static constexpr int kPending = 0, kRunning = 1, kDone = 2, kFailed = 3;
  struct Task {
    std::function<void()> work;
    std::vector<int> after;
    bool caller_only;
  };
  std::vector<Task> tasks_;
  std::vector<double> seconds_;

  void timed(std::size_t k) {
    const auto start = std::chrono::steady_clock::now();
    tasks_[k].work();
    seconds_[k] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  // One thread's loop: claim the first ready task (in `order`) this thread may run, run it,
  // until none is left for it. A pending task whose dependency failed fails unrun.
  void work_through(const std::vector<std::size_t>& order, std::vector<std::atomic<int>>& state, std::vector<std::exception_ptr>& error,
                    bool caller) {
    const std::size_t n = tasks_.size();
    for (;;) {
      bool left = false;  // a task this thread may run is pending, its dependencies not yet done
      bool ran = false;
      for (std::size_t q = 0; q < n && !ran; ++q) {
        const std::size_t k = order[q];
        const Task& t = tasks_[k];
        if (t.caller_only && !caller) continue;
        if (state[k].load(std::memory_order_acquire) != kPending) continue;
        bool ready = true, failed = false;
        for (int d : t.after) {
          const int s = state[static_cast<std::size_t>(d)].load(std::memory_order_acquire);
          failed = failed || s == kFailed;
          ready = ready && s == kDone;
        }
        if (failed) {
          int expected = kPending;
          state[k].compare_exchange_strong(expected, kFailed, std::memory_order_acq_rel);
          continue;
        }
        if (!ready) {
          left = true;
          continue;
        }
        int expected = kPending;
        if (!state[k].compare_exchange_strong(expected, kRunning, std::memory_order_acq_rel)) continue;  // the other thread took it
        try {
          timed(k);
          state[k].store(kDone, std::memory_order_release);
        } catch (...) {
          error[k] = std::current_exception();
          state[k].store(kFailed, std::memory_order_release);
        }
        ran = true;
      }
      if (ran) continue;
      if (!left) return;  // none of this thread's tasks is pending (the region's end joins the other's)
      std::this_thread::yield();  // wait for a dependency on the other thread
    }
  }
};

//! rows(j) for j = 0 .. rows_count - 1, on two threads when `two` (the even rows and the odd
//! ones, as two tasks of a TaskGraph), else in order; rows(j) must write its row's values only.
//! An exception is the one the rows in order would have thrown first (that of the lowest row
//! that threw: each half stops at its first).
template <class Rows> void for_rows(bool two, int rows_count, Rows&& rows) {
  if (!two) {
    for (int j = 0; j < rows_count; ++j) rows(j);
    return;
  }
  std::array<std::exception_ptr, 2> error;
  std::array<int, 2> failed{rows_count, rows_count};
  TaskGraph t;
  for (int first : {0, 1})
    t.add([&, first] {
      for (int j = first; j < rows_count; j += 2) {
        try {
          rows(j);
        } catch (...) {
          error[static_cast<std::size_t>(first)] = std::current_exception();
          failed[static_cast<std::size_t>(first)] = j;
          return;
        }
      }
    });
  t.run(true);
  if (error[0] || error[1]) std::rethrow_exception(error[failed[0] < failed[1] ? 0 : 1]);
}

}  // namespace hsgsim::cfd
