#pragma once
// Counts heap allocations in a test executable: malloc, calloc, realloc (and so operator new and
// Eigen's dynamic matrices, which allocate through malloc) are interposed by
// allocation_counter.cpp, which every test executable links through walk_test_support.
//
//   const long n = walk::test::allocationsDuring([&] { controller.plan(...); });
//   EXPECT_EQ(n, 0);
#include <utility>

namespace walk::test {

// Allocations made by this process so far (all threads).
long allocationCount();

template <class F>
long allocationsDuring(F&& f) {
  const long before = allocationCount();
  std::forward<F>(f)();
  return allocationCount() - before;
}

}  // namespace walk::test
