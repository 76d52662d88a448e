// app/ordered_worker.h: jobs run one after another, in submission order, on one background
// thread, while the caller goes on (the render loop hands it each frame's encoding, writing and
// recording, and renders the next frame meanwhile).
//
//   app::OrderedWorker w(/*capacity=*/2);
//   w.submit([frame = std::move(f)] { write_and_record(frame); });  // blocks while 2 jobs wait
//   w.finish();                                                        // all done; rethrows
//
// At most `capacity` jobs wait (the one running not counted), so memory stays bounded. A job
// that throws stops the worker: the jobs after it are dropped, and the exception is rethrown
// by the next submit() and by finish(). The destructor runs what is queued (every queued job is
// a complete frame, worth keeping) and joins the thread; it never throws.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace app {

class OrderedWorker {
 public:
  explicit OrderedWorker(std::size_t capacity);
  ~OrderedWorker();
  OrderedWorker(const OrderedWorker&) = delete;
  OrderedWorker& operator=(const OrderedWorker&) = delete;

  void submit(std::function<void()> job);
  // Waits until every submitted job has run; rethrows the first job's exception, if any.
  void finish();

 private:
  void run();
  void rethrow_locked();
  std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::function<void()>> jobs_;
  bool running_job_ = false, stopping_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace app
