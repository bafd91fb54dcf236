// A small fixed thread pool for the per-interval work of collocation (docs/theory.md section 2:
// model evaluations at the collocation points, the local eliminations of the condensation, the
// orbit measures' quadrature), and the executor that pairs it with one model instance per worker.
//
// Determinism: work is split into contiguous chunks of intervals, chunk w to worker w; each
// interval writes its own slots and every reduction is done afterwards, on the calling thread, in
// interval order. The results are therefore bitwise identical whatever the number of threads.
#pragma once

#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <thread>
#include <vector>

namespace swimcont {

class Model;

// The thread count a run uses when its settings say 0: all cores (std::thread::hardware_concurrency),
// unless set_default_thread_count chose another (the command line's --threads).
int default_thread_count();
// 0 restores "all cores"; negative values are taken as 1.
void set_default_thread_count(int threads);
// threads > 0: itself; 0: default_thread_count().
int resolve_thread_count(int threads);

class ThreadPool {
 public:
  // threads >= 1 (smaller values are taken as 1): threads - 1 workers are started, the calling
  // thread is worker 0.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }
  // Runs task(w) for w = 0..size()-1, w = 0 on the calling thread, and returns when all have
  // returned. An exception of a task is rethrown here (that of the lowest w when several threw).
  // A call from inside a task, or while another thread's call runs, runs the tasks one after
  // the other on the calling thread (never deadlocks).
  void run(const std::function<void(int)>& task);

 private:
  void work(int worker);
  std::vector<std::thread> workers_;
  std::atomic<uint64_t> generation_{0};
  std::atomic<int> remaining_{0};
  std::atomic<bool> busy_{false};
  bool stop_ = false;
  const std::function<void(int)>* task_ = nullptr;
  std::vector<std::exception_ptr> errors_;
};

// A thread pool with one instance of a model per worker (worker 0: the model itself, the others
// clones: a model instance may cache and is then not thread safe, docs/model.md).
class IntervalExecutor {
 public:
  IntervalExecutor(const Model& model, int threads);
  ~IntervalExecutor();

  int threads() const { return pool_ ? pool_->size() : 1; }
  const Model& base_model() const { return *base_; }
  const Model& model(int worker) const;
  // body(worker, begin, end) over [0, count) in contiguous chunks, chunk w = [count w / W,
  // count (w + 1) / W) to worker w (W = threads(), or 1 when count < 2 * min_chunk).
  void for_chunks(int count, const std::function<void(int, int, int)>& body, int min_chunk = 1) const;

 private:
  const Model* base_;
  std::vector<std::unique_ptr<Model>> clones_;  // workers 1..W-1
  std::unique_ptr<ThreadPool> pool_;
};

}  // namespace swimcont
