// Exceptions and OpenMP regions (issue #6). An exception that leaves the
// structured block of an OpenMP construct on any thread -- the body of a
// `parallel` or `parallel for`, worker or not -- calls std::terminate: the
// host's process would die inside a C ABI library that promises never to
// abort. Every region whose body can throw (bad_alloc, asmesh::Error from
// fail()) therefore runs its body through a ParallelErrors:
//
//   ParallelErrors errors;
//   #pragma omp parallel for schedule(static) if (n > kParallelMin)
//   for (index_t v = 0; v < n; ++v)
//     errors.run([&] {
//       if (mesh.vertex_deleted(v)) return;  // `continue` becomes `return`
//       ...
//     });
//   errors.rethrow();  // after the region, on the calling thread
//
// run() catches on the thread that threw and keeps the first exception (the
// first to be caught, whichever thread); once one is kept, later bodies on
// every thread are skipped, so the loop ends early and its outputs are
// incomplete: the caller must not use them (rethrow() makes that so). The
// same object may guard several `omp for` loops of one `omp parallel`
// region; rethrow() goes after the region's end, whose barrier has every
// thread done with run(). Reduction variables may be captured by reference:
// the lambda is made inside the loop body, so it refers to the thread's
// private copy.
#pragma once

#include <atomic>
#include <exception>
#include <utility>

namespace asmesh {

class ParallelErrors {
 public:
  ParallelErrors() = default;
  ParallelErrors(const ParallelErrors&) = delete;
  ParallelErrors& operator=(const ParallelErrors&) = delete;

  /// Calls body() unless a body has already thrown; catches whatever it
  /// throws and keeps the first exception. Never throws.
  template <class Body>
  void run(Body&& body) noexcept {
    if (failed_.load(std::memory_order_relaxed)) return;
    try {
      std::forward<Body>(body)();
    } catch (...) {
      capture();
    }
  }

  /// Whether a body has thrown (also usable inside the region).
  bool failed() const noexcept { return failed_.load(std::memory_order_acquire); }

  /// Outside the region, on the calling thread: throws the exception kept,
  /// if any (once; the object is then clear again).
  void rethrow() {
    if (!failed_.load(std::memory_order_acquire)) return;
    std::exception_ptr e = std::move(error_);
    error_ = nullptr;
    claimed_.store(false, std::memory_order_relaxed);
    failed_.store(false, std::memory_order_relaxed);
    std::rethrow_exception(std::move(e));
  }

 private:
  void capture() noexcept {
    // The first thread to claim the slot stores its exception; the others'
    // are dropped (their exception objects freed as their handlers end).
    // std::current_exception does not allocate (it shares the object).
    if (claimed_.exchange(true, std::memory_order_acq_rel)) return;
    error_ = std::current_exception();
    failed_.store(true, std::memory_order_release);
  }

  std::atomic<bool> claimed_{false};
  std::atomic<bool> failed_{false};
  std::exception_ptr error_;
};

}  // namespace asmesh
