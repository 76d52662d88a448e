#include "app/ordered_worker.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace app {
namespace {

TEST(OrderedWorker, RunsJobsInSubmissionOrderOffTheCallersThread) {
  std::vector<int> order;
  std::mutex m;
  const std::thread::id caller = std::this_thread::get_id();
  bool elsewhere = true;
  OrderedWorker w(2);
  for (int i = 0; i < 50; ++i) {
    w.submit([&, i] {
      std::lock_guard<std::mutex> lock(m);
      order.push_back(i);
      elsewhere = elsewhere && std::this_thread::get_id() != caller;
    });
  }
  w.finish();
  ASSERT_EQ(order.size(), 50u);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(order[static_cast<std::size_t>(i)], i);
  EXPECT_TRUE(elsewhere);
}

TEST(OrderedWorker, AtMostCapacityJobsWait) {
  // While the first job is held, the submitter can queue `capacity` more and then blocks.
  std::atomic<bool> release{false};
  std::atomic<int> submitted{0};
  OrderedWorker w(2);
  std::thread producer([&] {
    w.submit([&] {
      while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    });
    ++submitted;
    for (int i = 0; i < 3; ++i) {
      w.submit([] {});
      ++submitted;
    }
  });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (submitted < 3 && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(submitted.load(), 3);  // the held job, then 2 waiting; the 4th submit blocks
  release = true;
  producer.join();
  w.finish();
  EXPECT_EQ(submitted.load(), 4);
}

TEST(OrderedWorker, AFailedJobStopsTheRestAndIsRethrown) {
  std::atomic<int> ran{0};
  OrderedWorker w(8);
  w.submit([&] { ++ran; });
  w.submit([] { throw std::runtime_error("disk full"); });
  bool later_refused = false;
  try {
    for (int i = 0; i < 100; ++i) w.submit([&] { ++ran; });
    w.finish();
  } catch (const std::runtime_error& e) {
    later_refused = std::string(e.what()) == "disk full";
  }
  EXPECT_TRUE(later_refused);
  EXPECT_EQ(ran.load(), 1);  // every job after the failing one is dropped, never run
  EXPECT_THROW(w.finish(), std::runtime_error);
}

TEST(OrderedWorker, TheDestructorRunsWhatIsQueued) {
  std::atomic<int> ran{0};
  {
    OrderedWorker w(4);
    for (int i = 0; i < 4; ++i) {
      w.submit([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        ++ran;
      });
    }
  }  // e.g. an exception in the render loop: queued frames are still written
  EXPECT_EQ(ran.load(), 4);
}

}  // namespace
}  // namespace app
