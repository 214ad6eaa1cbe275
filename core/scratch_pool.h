// Per-worker scratch objects for parallel loops, owned by the caller (a sensor's workspace)
// instead of hidden thread_local state: each chunk of a core::ParallelFor takes one object for its
// duration and gives it back, so at most one object per thread is made and objects are reused
// between chunks and frames. Only for scratch whose contents never change results (caches whose
// hits give the values a miss computes).
#pragma once

#include <memory>
#include <mutex>
#include <utility>
#include <vector>

namespace tofir::core {

template <typename T>
class ScratchPool {
 public:
  // One object taken from the pool (a fresh one when none is free), given back on destruction.
  class Lease {
   public:
    explicit Lease(ScratchPool* pool) : pool_(pool), item_(pool->Take()) {}
    ~Lease() { pool_->Give(std::move(item_)); }
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    T* get() const { return item_.get(); }

   private:
    ScratchPool* pool_;
    std::unique_ptr<T> item_;
  };

  // Objects made so far (free and leased).
  int size() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return made_;
  }

 private:
  std::unique_ptr<T> Take() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (!free_.empty()) {
        std::unique_ptr<T> item = std::move(free_.back());
        free_.pop_back();
        return item;
      }
      ++made_;
    }
    return std::make_unique<T>();
  }
  void Give(std::unique_ptr<T> item) {
    const std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(item));
  }

  mutable std::mutex mutex_;
  std::vector<std::unique_ptr<T>> free_;
  int made_ = 0;
};

}  // namespace tofir::core
