#include "core/parallel_for.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core/error.h"

namespace yardstick {
namespace {

ParallelOptions Threads(int n) { return ParallelOptions{.num_threads = n, .min_items_per_thread = 1}; }

class ParallelForThreadsTest : public ::testing::TestWithParam<int> {};

TEST_P(ParallelForThreadsTest, InputErrorFromAWorkerKeepsItsTypeAndMessage) {
  try {
    ParallelFor(1000, Threads(GetParam()), [](size_t i) {
      if (i == 617) throw InputError("cannot read frame 'frames/000617.png'");
    });
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "cannot read frame 'frames/000617.png'");
  }
}

TEST_P(ParallelForThreadsTest, RuntimeErrorStaysARuntimeErrorNotAnInputError) {
  bool caught = false;
  try {
    ParallelFor(1000, Threads(GetParam()), [](size_t i) {
      if (i == 3) throw std::runtime_error("OSMesa: render framebuffer incomplete");
    });
  } catch (const InputError&) {
    ADD_FAILURE() << "a runtime_error came back as an InputError";
  } catch (const std::runtime_error& e) {
    caught = true;
    EXPECT_STREQ(e.what(), "OSMesa: render framebuffer incomplete");
  }
  EXPECT_TRUE(caught);
}

struct NotAStdException {
  int code;
};

TEST_P(ParallelForThreadsTest, AnyThrownTypeComesBack) {
  try {
    ParallelFor(100, Threads(GetParam()), [](size_t i) {
      if (i == 50) throw NotAStdException{42};
    });
    FAIL() << "no exception";
  } catch (const NotAStdException& e) {
    EXPECT_EQ(e.code, 42);
  }
}

TEST_P(ParallelForThreadsTest, EveryIndexOnceWithoutAThrow) {
  for (const size_t n : {size_t{0}, size_t{1}, size_t{7}, size_t{64}, size_t{129}, size_t{5000}}) {
    for (const size_t per_thread : {size_t{1}, size_t{64}}) {
      std::vector<std::atomic<int>> calls(n);
      ParallelFor(n, ParallelOptions{.num_threads = GetParam(), .min_items_per_thread = per_thread},
                  [&](size_t i) { calls[i].fetch_add(1); });
      for (size_t i = 0; i < n; ++i) ASSERT_EQ(calls[i].load(), 1) << "index " << i << " of " << n;
    }
  }
}

TEST_P(ParallelForThreadsTest, StopsSoonAfterTheFirstThrow) {
  // Whichever index runs first throws; each index takes 0.2 ms, so running them all would take
  // a second of one thread.
  constexpr size_t kN = 5000;
  std::atomic<bool> thrown{false};
  std::atomic<size_t> ran{0};
  EXPECT_THROW(ParallelFor(kN, Threads(GetParam()),
                           [&](size_t) {
                             ran.fetch_add(1);
                             if (!thrown.exchange(true)) throw std::runtime_error("first");
                             std::this_thread::sleep_for(std::chrono::microseconds(200));
                           }),
               std::runtime_error);
  if (GetParam() == 1) EXPECT_EQ(ran.load(), 1u);
  EXPECT_LT(ran.load(), kN / 10);
}

TEST_P(ParallelForThreadsTest, ThrowInANestedLoopKeepsItsType) {
  try {
    ParallelFor(8, Threads(GetParam()), [](size_t i) {
      ParallelFor(100, Threads(2), [i](size_t j) {
        if (i == 5 && j == 70) throw InputError("inner " + std::to_string(i) + "/" + std::to_string(j));
      });
    });
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "inner 5/70");
  }
}

INSTANTIATE_TEST_SUITE_P(Threads, ParallelForThreadsTest, ::testing::Values(1, 2, 8),
                         [](const ::testing::TestParamInfo<int>& info) { return std::to_string(info.param); });

std::vector<double> Work(int threads) {
  std::vector<double> out(3000);
  ParallelFor(out.size(), Threads(threads), [&](size_t i) {
    double x = 0.0;
    for (size_t k = 1; k <= 200; ++k) x += std::sin(static_cast<double>(i * k)) / static_cast<double>(k);
    out[i] = x;
  });
  return out;
}

TEST(ParallelForTest, SameResultForOneTwoAndEightThreads) {
  const std::vector<double> one = Work(1);
  EXPECT_EQ(Work(2), one);
  EXPECT_EQ(Work(8), one);
}

TEST(ParallelForTest, SmallJobsStayOnTheCallingThread) {
  // The default of 64 indices a thread: 127 indices are one thread's work whatever num_threads.
  std::set<std::thread::id> ids;
  std::mutex mutex;
  ParallelFor(127, 8, [&](size_t) {
    std::lock_guard lock(mutex);
    ids.insert(std::this_thread::get_id());
  });
  EXPECT_EQ(ids, std::set<std::thread::id>{std::this_thread::get_id()});
}

TEST(ParallelForTest, ThreadCountResolvesZeroToTheCores) {
  EXPECT_EQ(ThreadCount(3), 3);
  EXPECT_GE(ThreadCount(0), 1);
}

struct Made {
  std::thread::id maker = std::this_thread::get_id();
};

TEST(PerThreadTest, EachThreadGetsTheStateItBuilt) {
  std::atomic<int> built{0};
  PerThread<Made> states([&] {
    built.fetch_add(1);
    return std::make_unique<Made>();
  });
  std::mutex mutex;
  std::map<std::thread::id, const Made*> seen;
  for (int round = 0; round < 3; ++round) {
    ParallelFor(400, Threads(2), [&](size_t) {
      const Made& made = states.Local();
      EXPECT_EQ(made.maker, std::this_thread::get_id());
      std::lock_guard lock(mutex);
      auto [it, inserted] = seen.emplace(std::this_thread::get_id(), &made);
      EXPECT_EQ(it->second, &made) << "a thread got a second state";
    });
  }
  EXPECT_EQ(static_cast<size_t>(built.load()), seen.size());
  EXPECT_EQ(states.size(), seen.size());
  states.Local();  // the calling thread took part, so this builds nothing
  EXPECT_EQ(static_cast<size_t>(built.load()), seen.size());
  states.ReleaseLocal();
  EXPECT_EQ(states.size(), seen.size() - 1);
}

}  // namespace
}  // namespace yardstick
