// A small fixed thread pool for the per-interval work of collocation (docs/theory.md section 2:
// model evaluations at the collocation points, the local eliminations of the condensation, the
// orbit measures' quadrature), and the executor that pairs it with one model instance per worker.
//
// Determinism: work is split into contiguous chunks of intervals; each interval writes its own
// slots (whichever thread computes it, with that thread's own model instance, which computes
// what any other instance would) and every reduction is done afterwards, on the calling thread,
// in interval order. The results are therefore bitwise identical whatever the number of threads.
#pragma once

#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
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
  // Runs task(worker, chunk) once for every chunk = 0..chunks-1 and returns when all have
  // returned. The threads take the chunks in turn as they come (the caller too), so a worker the
  // system does not schedule delays nothing: the others take its share; `worker` names the
  // thread (0: the caller), so per-thread state (a model instance, a workspace) indexed by it is
  // never shared. An exception of a task is rethrown here (that of the lowest chunk when several
  // threw). A call from inside a task, or while another call runs, runs the chunks in order on
  // the calling thread as worker 0 (never deadlocks; only sound when worker 0's state is free).
  void run(int chunks, const std::function<void(int, int)>& task);

 private:
  struct Job {
    const std::function<void(int, int)>* task = nullptr;
    int chunks = 0;
    std::atomic<int> next{0}, done{0};
    std::vector<std::exception_ptr> errors;  // per chunk
  };
  void work(int worker);
  static void take_chunks(Job& job, int worker);
  std::vector<std::thread> workers_;
  std::atomic<uint64_t> generation_{0};
  std::atomic<bool> busy_{false};
  std::atomic<bool> stop_{false};
  std::mutex job_mutex_;
  std::shared_ptr<Job> job_;  // the current job (kept alive for workers that wake late)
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
  // body(worker, begin, end) over [0, count) in contiguous chunks of at least min_chunk
  // (a few per thread), each run once by whichever thread takes it; worker names that thread
  // (model(worker) and per-thread workspaces are its own). One thread when count < 2 min_chunk.
  void for_chunks(int count, const std::function<void(int, int, int)>& body, int min_chunk = 1) const;

 private:
  const Model* base_;
  std::vector<std::unique_ptr<Model>> clones_;  // workers 1..W-1
  std::unique_ptr<ThreadPool> pool_;
};

}  // namespace swimcont
