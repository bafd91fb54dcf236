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
constexpr int kSpins = 4000;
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
  errors_.resize(count);
  workers_.reserve(count - 1);
  for (int w = 1; w < count; ++w) workers_.emplace_back([this, w] { work(w); });
}

ThreadPool::~ThreadPool() {
  stop_ = true;
  generation_.fetch_add(1, std::memory_order_release);
  generation_.notify_all();
  for (auto& t : workers_) t.join();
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
    if (stop_) return;
    try {
      (*task_)(worker);
    } catch (...) {
      errors_[worker] = std::current_exception();
    }
    if (remaining_.fetch_sub(1, std::memory_order_acq_rel) == 1) remaining_.notify_one();
  }
}

void ThreadPool::run(const std::function<void(int)>& task) {
  bool expected = false;
  if (workers_.empty() || !busy_.compare_exchange_strong(expected, true)) {
    for (int w = 0; w < size(); ++w) task(w);  // in turn, in order: the same results
    return;
  }
  task_ = &task;
  std::fill(errors_.begin(), errors_.end(), nullptr);
  remaining_.store(static_cast<int>(workers_.size()), std::memory_order_relaxed);
  generation_.fetch_add(1, std::memory_order_release);
  generation_.notify_all();
  try {
    task(0);
  } catch (...) {
    errors_[0] = std::current_exception();
  }
  int left = remaining_.load(std::memory_order_acquire);
  for (int i = 0; i < kSpins && left != 0; ++i) {
    cpu_relax();
    left = remaining_.load(std::memory_order_acquire);
  }
  while (left != 0) {
    remaining_.wait(left, std::memory_order_acquire);
    left = remaining_.load(std::memory_order_acquire);
  }
  task_ = nullptr;
  busy_.store(false);
  for (const auto& e : errors_)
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
  const int w_count = threads();
  if (count <= 0) return;
  if (w_count == 1 || count < 2 * std::max(min_chunk, 1)) {
    body(0, 0, count);
    return;
  }
  pool_->run([&](int w) {
    const int begin = static_cast<int>(static_cast<int64_t>(count) * w / w_count);
    const int end = static_cast<int>(static_cast<int64_t>(count) * (w + 1) / w_count);
    if (begin < end) body(w, begin, end);
  });
}

}  // namespace swimcont
