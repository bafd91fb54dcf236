#include "core/thread_pool.hpp"

#include "core/model.hpp"

#include <algorithm>

namespace swimcont {

namespace {
std::atomic<int> g_default_threads{0};  // 0: all cores

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// Spins before sleeping: the Newton loop hands out work every few tens of microseconds, sooner
// than a sleeping thread wakes; beyond the spin the wait sleeps (futex), so an idle pool costs
// nothing.
constexpr int kSpins = 2000;
}  // namespace

int default_thread_count() {
  const int chosen = g_default_threads.load();
  if (chosen > 0) return chosen;
  return std::max(1u, std::thread::hardware_concurrency());
}

void set_default_thread_count(int threads) { g_default_threads.store(std::max(threads, 0)); }

int resolve_thread_count(int threads) { return threads > 0 ? threads : default_thread_count(); }

ThreadPool::ThreadPool(int threads) {
  const int count = std::max(threads, 1);
  workers_.reserve(count - 1);
  for (int w = 1; w < count; ++w) workers_.emplace_back([this, w] { work(w); });
}

ThreadPool::~ThreadPool() {
  stop_.store(true);
  generation_.fetch_add(1, std::memory_order_release);
  generation_.notify_all();
  for (auto& t : workers_) t.join();
}

void ThreadPool::take_chunks(Job& job, int worker) {
  for (int c = job.next.fetch_add(1); c < job.chunks; c = job.next.fetch_add(1)) {
    try {
      (*job.task)(worker, c);
    } catch (...) {
      job.errors[c] = std::current_exception();
    }
    if (job.done.fetch_add(1, std::memory_order_acq_rel) + 1 == job.chunks) job.done.notify_all();
  }
}

void ThreadPool::work(int worker) {
  uint64_t seen = 0;
  while (true) {
    uint64_t now = generation_.load(std::memory_order_acquire);
    for (int i = 0; i < kSpins && now == seen; ++i) {
      cpu_relax();
      now = generation_.load(std::memory_order_acquire);
    }
    while (now == seen) {
      generation_.wait(seen, std::memory_order_acquire);
      now = generation_.load(std::memory_order_acquire);
    }
    seen = now;
    if (stop_.load()) return;
    std::shared_ptr<Job> job;
    {
      std::lock_guard<std::mutex> lock(job_mutex_);
      job = job_;
    }
    // A job finished before this worker woke has no chunk left: its task is never touched.
    if (job) take_chunks(*job, worker);
  }
}

void ThreadPool::run(int chunks, const std::function<void(int, int)>& task) {
  if (chunks <= 0) return;
  bool expected = false;
  if (workers_.empty() || chunks == 1 || !busy_.compare_exchange_strong(expected, true)) {
    for (int c = 0; c < chunks; ++c) task(0, c);  // in order: the same results
    return;
  }
  auto job = std::make_shared<Job>();
  job->task = &task;
  job->chunks = chunks;
  job->errors.resize(chunks);
  {
    std::lock_guard<std::mutex> lock(job_mutex_);
    job_ = job;
  }
  generation_.fetch_add(1, std::memory_order_release);
  generation_.notify_all();
  take_chunks(*job, 0);
  // Only chunks that a worker has taken and not finished are left to wait for.
  int done = job->done.load(std::memory_order_acquire);
  for (int i = 0; i < kSpins && done != chunks; ++i) {
    cpu_relax();
    done = job->done.load(std::memory_order_acquire);
  }
  while (done != chunks) {
    job->done.wait(done, std::memory_order_acquire);
    done = job->done.load(std::memory_order_acquire);
  }
  {
    std::lock_guard<std::mutex> lock(job_mutex_);
    job_.reset();
  }
  busy_.store(false);
  for (const auto& e : job->errors)
    if (e) std::rethrow_exception(e);
}

IntervalExecutor::IntervalExecutor(const Model& model, int threads) : base_(&model) {
  const int count = std::max(threads, 1);
  for (int w = 1; w < count; ++w) clones_.push_back(model.clone());
  if (count > 1) pool_ = std::make_unique<ThreadPool>(count);
}

IntervalExecutor::~IntervalExecutor() = default;

const Model& IntervalExecutor::model(int worker) const { return worker == 0 ? *base_ : *clones_[worker - 1]; }

void IntervalExecutor::for_chunks(int count, const std::function<void(int, int, int)>& body, int min_chunk) const {
  if (count <= 0) return;
  const int w_count = threads();
  // Chunks of at least min_chunk intervals, a few per thread (so that a thread the system
  // holds back leaves its share to the others); the results do not depend on the split.
  const int chunks = std::min(std::max(count / std::max(min_chunk, 1), 1), 4 * w_count);
  if (w_count == 1 || chunks < 2) {
    body(0, 0, count);
    return;
  }
  pool_->run(chunks, [&](int worker, int chunk) {
    const int begin = static_cast<int>(static_cast<int64_t>(count) * chunk / chunks);
    const int end = static_cast<int>(static_cast<int64_t>(count) * (chunk + 1) / chunks);
    if (begin < end) body(worker, begin, end);
  });
}

}  // namespace swimcont
