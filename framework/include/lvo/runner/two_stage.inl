// Implementation of lvo::run_two_stage (included by odometry.hpp): a bounded hand-off queue
// between one producer thread and the calling (consumer) thread.
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>

namespace lvo {

template <class T>
void run_two_stage(int threads, const std::function<std::optional<T>()>& produce, const std::function<void(T&&)>& consume,
                   int depth) {
  if (threads <= 1) {
    while (std::optional<T> item = produce()) consume(std::move(*item));
    return;
  }
  std::mutex m;
  std::condition_variable changed;
  std::deque<T> queue;
  bool produced_all = false, stop = false;
  std::exception_ptr producer_error;

  std::thread worker([&] {
    try {
      for (;;) {
        {
          std::unique_lock<std::mutex> lock(m);
          changed.wait(lock, [&] { return stop || static_cast<int>(queue.size()) < depth; });
          if (stop) break;
        }
        std::optional<T> item = produce();  // outside the lock: this is the overlapped work
        const std::lock_guard<std::mutex> lock(m);
        if (!item) break;
        queue.push_back(std::move(*item));
        changed.notify_all();
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(m);
      producer_error = std::current_exception();
    }
    const std::lock_guard<std::mutex> lock(m);
    produced_all = true;
    changed.notify_all();
  });

  auto stop_worker = [&] {
    {
      const std::lock_guard<std::mutex> lock(m);
      stop = true;
      changed.notify_all();
    }
    worker.join();
  };
  try {
    for (;;) {
      std::optional<T> item;
      {
        std::unique_lock<std::mutex> lock(m);
        changed.wait(lock, [&] { return !queue.empty() || produced_all; });
        if (queue.empty()) break;  // produced_all and drained
        item.emplace(std::move(queue.front()));
        queue.pop_front();
        changed.notify_all();
      }
      consume(std::move(*item));
    }
  } catch (...) {
    stop_worker();
    throw;
  }
  stop_worker();
  if (producer_error) std::rethrow_exception(producer_error);
}

}  // namespace lvo
