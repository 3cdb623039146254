// Exceptions out of parallel loops: an exception must not leave an OpenMP region, so each
// iteration runs through an ExceptionCollector, which keeps the exception of the lowest
// iteration index (the same one at any thread count) and rethrows it after the loop.
#pragma once

#include <exception>
#include <limits>
#include <mutex>

namespace mfv {

class ExceptionCollector {
 public:
  template <typename F>
  void run(long index, F&& f) noexcept {
    try {
      f();
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (index < index_) {
        index_ = index;
        first_ = std::current_exception();
      }
    }
  }
  /// Rethrows the exception of the lowest failing index, if any.
  void rethrow() const {
    if (first_) std::rethrow_exception(first_);
  }

 private:
  std::mutex mutex_;
  long index_ = std::numeric_limits<long>::max();
  std::exception_ptr first_;
};

}  // namespace mfv
