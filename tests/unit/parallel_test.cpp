// ParallelErrors (core/parallel.hpp, issue #6): an exception thrown inside an
// OpenMP region, on a worker thread or the calling one, must arrive on the
// caller after the region instead of terminating the process.
#include "core/parallel.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <cstdint>
#include <new>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core/error.hpp"
#include "test_support.hpp"

namespace asmesh {
namespace {

constexpr int kThreads = 4;

using ::test::Threads;

TEST(ParallelErrors, ErrorOnAWorkerThreadArrivesOnTheCaller) {
  const Threads threads(kThreads);
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<int> team{0};
  std::thread::id thrower;
  ParallelErrors errors;
  const int n = 1000;
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    // Outside run(): once the error is caught, later bodies are skipped, and
    // the last thread may throw before thread 0 reaches i = 0.
    if (i == 0) team = omp_get_num_threads();
    errors.run([&] {
      // The last chunk of a static schedule belongs to the last thread.
      if (i == n - 1) {
        thrower = std::this_thread::get_id();
        fail(ASM_E_INVALID_MESH, "vertex ", i, " is broken");
      }
    });
  }
  ASSERT_EQ(team.load(), kThreads);
  EXPECT_NE(thrower, caller);  // really thrown on a worker
  try {
    errors.rethrow();
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(std::this_thread::get_id(), caller);
    EXPECT_EQ(e.status(), ASM_E_INVALID_MESH);
    EXPECT_STREQ(e.what(), "vertex 999 is broken");
  }
  errors.rethrow();  // cleared: nothing more to throw
}

TEST(ParallelErrors, LibraryExceptionsOnEveryThread) {
  const Threads threads(kThreads);
  for (int kind = 0; kind < 2; ++kind) {
    ParallelErrors errors;
    std::atomic<int> thrown{0};
#pragma omp parallel for schedule(static, 1)
    for (int i = 0; i < kThreads; ++i)
      errors.run([&] {
        ++thrown;
        if (kind == 0) throw std::bad_alloc();
        // A container's own failure (without allocating: the sanitizers and
        // valgrind would stop a real out-of-memory allocation).
        std::vector<double> v;
        v.reserve(v.max_size() + 1);
      });
    EXPECT_GE(thrown.load(), 1);
    if (kind == 0) {
      EXPECT_THROW(errors.rethrow(), std::bad_alloc);
    } else {
      EXPECT_THROW(errors.rethrow(), std::length_error);
    }
  }
}

TEST(ParallelErrors, OneOfManyExceptionsIsKept) {
  const Threads threads(kThreads);
  ParallelErrors errors;
#pragma omp parallel for schedule(static, 1)
  for (int i = 0; i < 64; ++i)
    errors.run([&] { throw std::runtime_error("thrown at " + std::to_string(i)); });
  try {
    errors.rethrow();
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("thrown at ", 0), 0u) << e.what();
  }
}

TEST(ParallelErrors, AnyExceptionTypeIsCarried) {
  const Threads threads(kThreads);
  ParallelErrors errors;
#pragma omp parallel
  {
    errors.run([&] {
      if (omp_get_thread_num() == 1) throw 42;
    });
  }
  try {
    errors.rethrow();
    FAIL() << "no exception";
  } catch (int x) {
    EXPECT_EQ(x, 42);
  }
}

TEST(ParallelErrors, SeveralLoopsInOneRegionWithAReduction) {
  const Threads threads(kThreads);
  const int n = 4000;
  std::vector<int> first(n, 0), third(n, 0);
  long sum = 0;
  ParallelErrors errors;
#pragma omp parallel
  {
#pragma omp for schedule(static)
    for (int i = 0; i < n; ++i) errors.run([&] { first[i] = 1; });
#pragma omp for schedule(static) reduction(+ : sum)
    for (int i = 0; i < n; ++i)
      errors.run([&] {
        sum += i;
        if (i == n / 2 + 7) fail(ASM_E_INTERNAL, "in the second loop");
      });
#pragma omp for schedule(static)
    for (int i = 0; i < n; ++i) errors.run([&] { third[i] = 1; });
  }
  for (int i = 0; i < n; ++i) ASSERT_EQ(first[i], 1) << i;  // before the throw: complete
  for (int i = 0; i < n; ++i) ASSERT_EQ(third[i], 0) << i;  // after it: skipped everywhere
  EXPECT_TRUE(errors.failed());
  EXPECT_THROW(errors.rethrow(), Error);
  EXPECT_FALSE(errors.failed());
}

TEST(ParallelErrors, LaterBodiesAreSkipped) {
  const Threads threads(1);  // one thread: the order is the loop's
  ParallelErrors errors;
  int ran = 0;
#pragma omp parallel for schedule(static)
  for (int i = 0; i < 100; ++i)
    errors.run([&] {
      ++ran;
      if (i == 10) throw std::runtime_error("ten");
    });
  EXPECT_EQ(ran, 11);
  EXPECT_THROW(errors.rethrow(), std::runtime_error);
}

TEST(ParallelErrors, NothingThrownRunsEverythingAndIsReusable) {
  const Threads threads(kThreads);
  ParallelErrors errors;
  const int n = 10000;
  std::vector<std::int8_t> done(n, 0);
  for (int round = 0; round < 3; ++round) {
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i)
      errors.run([&] {
        if (round == 1 && i == 5) throw std::runtime_error("round 1");
        if (round != 1) done[i] = static_cast<std::int8_t>(done[i] + 1);
      });
    if (round == 1) {
      EXPECT_THROW(errors.rethrow(), std::runtime_error);
    } else {
      EXPECT_NO_THROW(errors.rethrow());
    }
  }
  for (int i = 0; i < n; ++i) ASSERT_EQ(done[i], 2) << i;  // rounds 0 and 2, after the failure
}

}  // namespace
}  // namespace asmesh
