// cfd::TaskGraph: the dependencies hold on two threads, caller-only tasks stay on the calling
// thread, both threads work, and a failure is the one the tasks in order would have thrown.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "cfd/solver/task_graph.hpp"

using hsgsim::cfd::TaskGraph;

namespace {
void busy(double seconds) {  // a task that takes time (a sleep could let one thread run all)
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
  }
}
// the threads OpenMP gives a region that asks for two (1 under a thread limit or OMP_DYNAMIC)
int team_of_two() {
  int team = 1;
#ifdef _OPENMP
#pragma omp parallel num_threads(2)
  {
#pragma omp single
    team = omp_get_num_threads();
  }
#endif
  return team;
}
// waits (up to 10 s: a loaded machine may start the second thread late) for `flag`
bool wait_for(const std::atomic<bool>& flag) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!flag && std::chrono::steady_clock::now() < give_up) std::this_thread::yield();
  return flag;
}
}  // namespace

// the shape of a two-fluid step: a, b, c independent; d after b, c; e after a, b; f after a, c.
// Each task records when it started and ended (a shared counter of events); each must start
// after its dependencies ended, on either thread count, over many runs with varied lengths.
TEST(TaskGraph, RunsEachTaskOnceAfterItsDependencies) {
  for (bool two : {false, true})
    for (int rep = 0; rep < 200; ++rep) {
      std::atomic<int> clock{0};
      std::vector<int> start(6, -1), end(6, -1), runs(6, 0);
      TaskGraph g;
      auto task = [&](int k) {
        return [&, k] {
          start[static_cast<std::size_t>(k)] = clock++;
          ++runs[static_cast<std::size_t>(k)];
          busy(1e-6 * ((rep * 7 + k * 13) % 40));
          end[static_cast<std::size_t>(k)] = clock++;
        };
      };
      const int a = g.add(task(0)), b = g.add(task(1)), c = g.add(task(2), {}, true);
      g.add(task(3), {b, c});
      g.add(task(4), {a, b}, true);
      g.add(task(5), {a, c});
      g.run(two);
      const std::vector<std::vector<int>> after{{}, {}, {}, {1, 2}, {0, 1}, {0, 2}};
      for (int k = 0; k < 6; ++k) {
        ASSERT_EQ(runs[static_cast<std::size_t>(k)], 1) << "task " << k;
        for (int d : after[static_cast<std::size_t>(k)]) EXPECT_LT(end[static_cast<std::size_t>(d)], start[static_cast<std::size_t>(k)]) << k << " after " << d;
      }
      if (!two)  // one thread: in the order added
        for (int k = 1; k < 6; ++k) EXPECT_EQ(start[static_cast<std::size_t>(k)], end[static_cast<std::size_t>(k - 1)] + 1);
    }
}

// caller-only tasks (hypre's) run on the calling thread; with two threads the others are
// shared: the first (caller-only) task waits for the second, so that only the other thread can
// run the second (a wait of up to 10 s: a loaded machine may start that thread late)
TEST(TaskGraph, CallerOnlyTasksStayOnTheCallingThreadAndTwoThreadsShareTheRest) {
  if (team_of_two() < 2) GTEST_SKIP() << "OpenMP gives one thread here (or there is no OpenMP)";
  const std::thread::id caller = std::this_thread::get_id();
  for (int rep = 0; rep < 5; ++rep) {
    std::vector<std::thread::id> on(6);
    std::atomic<bool> second_started{false};
    bool saw_second = false;
    TaskGraph g;
    g.add(
        [&] {
          on[0] = std::this_thread::get_id();
          saw_second = wait_for(second_started);
        },
        {}, true);
    g.add([&] {
      on[1] = std::this_thread::get_id();
      second_started = true;
    });
    for (int k = 2; k < 6; ++k)
      g.add(
          [&, k] {
            on[static_cast<std::size_t>(k)] = std::this_thread::get_id();
            busy(1e-4);
          },
          {}, k % 2 == 0);
    g.run(true);
    EXPECT_TRUE(saw_second) << "the second thread did not run a task in 10 s";
    EXPECT_NE(on[1], caller);
    for (int k = 0; k < 6; k += 2) EXPECT_EQ(on[static_cast<std::size_t>(k)], caller) << "caller-only task " << k;
  }
}

// a task that throws: its dependents are not run, the others are; run() rethrows the earliest
// failure in the order added, on one thread as on two
TEST(TaskGraph, RethrowsTheEarliestFailureAndSkipsItsDependents) {
  for (bool two : {false, true}) {
    std::vector<int> ran(5, 0);
    TaskGraph g;
    const int a = g.add([&] {
      ran[0] = 1;
      busy(1e-3);  // b fails first in time, a first in order
      throw std::runtime_error("a");
    });
    const int b = g.add([&] {
      ran[1] = 1;
      throw std::runtime_error("b");
    });
    g.add([&] { ran[2] = 1; }, {a});
    const int d = g.add([&] { ran[3] = 1; }, {b}, true);
    g.add([&] { ran[4] = 1; }, {d});
    try {
      g.run(two);
      ADD_FAILURE() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), "a") << (two ? "two threads" : "one");
    }
    EXPECT_EQ(ran[0], 1);
    EXPECT_EQ(ran[2], 0);  // after a
    EXPECT_EQ(ran[3], 0);  // after b
    EXPECT_EQ(ran[4], 0);  // after d (not run)
    if (!two) EXPECT_EQ(ran[1], 0);  // in order, a's failure ends the run
  }
}

// with costs, a free thread takes the ready task with the longest chain after it: while the
// caller is held in a caller-only task, the other thread runs c (its chain 10 + 1) before b (5)
// though b was added first; without costs, in the order added; the order on one thread is
// always the order added
TEST(TaskGraph, AFreeThreadTakesTheLongestChainFirst) {
  if (team_of_two() < 2) GTEST_SKIP() << "OpenMP gives one thread here (or there is no OpenMP)";
  for (bool with_costs : {true, false}) {
    std::vector<char> order;
    std::atomic<bool> both{false};
    std::atomic<int> done{0};
    bool saw = false;
    TaskGraph g;
    g.add([&] { saw = wait_for(both); }, {}, true);  // a: holds the caller
    auto log = [&](char name) {
      return [&, name] {
        order.push_back(name);  // only the second thread runs b, c, d (the caller is held)
        if (++done == 3) both = true;
      };
    };
    const int b = g.add(log('b'));
    const int c = g.add(log('c'));
    g.add(log('d'), {c});
    (void)b;
    g.run(true, with_costs ? std::vector<double>{100.0, 5.0, 10.0, 1.0} : std::vector<double>{});
    EXPECT_TRUE(saw);
    const std::string got(order.begin(), order.end());
    EXPECT_EQ(got, with_costs ? "cbd" : "bcd") << (with_costs ? "with costs" : "without");
  }
  TaskGraph g;
  std::string order;
  for (char name : {'x', 'y', 'z'}) g.add([&, name] { order += name; });
  g.run(false, {1.0, 2.0, 3.0});
  EXPECT_EQ(order, "xyz");
  EXPECT_THROW(g.run(true, {1.0}), std::invalid_argument);  // one cost per task
  EXPECT_EQ(g.seconds().size(), 3U);
}

TEST(TaskGraph, RefusesADependencyOnALaterTask) {
  TaskGraph g;
  EXPECT_THROW(g.add([] {}, {0}), std::invalid_argument);
  const int a = g.add([] {});
  EXPECT_THROW(g.add([] {}, {a + 1}), std::invalid_argument);
  EXPECT_THROW(g.add([] {}, {-1}), std::invalid_argument);
}
