#include "app/ordered_worker.h"

#include <algorithm>
#include <utility>

namespace app {

OrderedWorker::OrderedWorker(std::size_t capacity) : capacity_(std::max<std::size_t>(capacity, 1)), thread_([this] { run(); }) {}

OrderedWorker::~OrderedWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void OrderedWorker::rethrow_locked() {
  if (error_) std::rethrow_exception(error_);
}

void OrderedWorker::submit(std::function<void()> job) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return error_ || jobs_.size() < capacity_; });
  rethrow_locked();
  jobs_.push_back(std::move(job));
  lock.unlock();
  changed_.notify_all();
}

void OrderedWorker::finish() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return error_ || (jobs_.empty() && !running_job_); });
  rethrow_locked();
}

void OrderedWorker::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return !jobs_.empty() || stopping_; });
    if (jobs_.empty() || error_) {
      if (stopping_) return;
      jobs_.clear();
      continue;
    }
    std::function<void()> job = std::move(jobs_.front());
    jobs_.pop_front();
    running_job_ = true;
    lock.unlock();
    changed_.notify_all();  // a slot is free
    std::exception_ptr failed;
    try {
      job();
    } catch (...) {
      failed = std::current_exception();
    }
    lock.lock();
    running_job_ = false;
    if (failed && !error_) error_ = failed;
    if (error_) jobs_.clear();
    changed_.notify_all();
  }
}

}  // namespace app
