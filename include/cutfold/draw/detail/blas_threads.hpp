// The BLAS's threads, held to one while a scope runs: UMFPACK's LU
// (tutte.cpp).
//
// Not a public header (detail/ is not installed).
//
// UMFPACK's frontal matrices on a surface's Tutte system are small, so
// OpenBLAS's second thread gains nothing on them, and after each call it
// spins (sched_yield) for a while before it sleeps. On this machine's two
// cores that spinning took the core from the thread preparing the
// optimizer's system at the same time: at 603k unknowns (bunny00.off
// subdivided twice) the first LU took 6.5 s with two BLAS threads and 3.1 s
// with one, the second 3.1 s either way (docs/decisions.md, "Memory and pages").
//
// The BLAS is whatever libblas.so.3 Debian's alternatives chose; only
// OpenBLAS has these entry points, so they are looked up at run time and a
// reference BLAS (single-threaded anyway) is left alone. The thread count
// is the process's, as OpenBLAS keeps it: it is restored when the last
// scope ends.
#pragma once

#include <dlfcn.h>

#include <mutex>

namespace cutfold::detail {

// Scopes may overlap on several threads (a morph maps its two surfaces at
// once): the first to enter holds the BLAS at one thread and the last to
// leave gives the count back, so every LU inside any of them runs on one
// thread and its result does not depend on the other thread's timing.
class OneBlasThread {
 public:
  OneBlasThread() {
    Blas& b = blas();
    if (!b.set) return;
    held_ = true;
    std::lock_guard<std::mutex> lock(b.mutex);
    if (b.holders++ == 0) {
      b.before = b.get();
      if (b.before > 1) b.set(1);
    }
  }
  ~OneBlasThread() {
    if (!held_) return;
    Blas& b = blas();
    std::lock_guard<std::mutex> lock(b.mutex);
    if (--b.holders == 0 && b.before > 1) b.set(b.before);
  }
  OneBlasThread(const OneBlasThread&) = delete;
  OneBlasThread& operator=(const OneBlasThread&) = delete;

 private:
  // OpenBLAS's entry points (both or neither) and the process's one hold.
  struct Blas {
    void (*set)(int) = reinterpret_cast<void (*)(int)>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
    int (*get)() = reinterpret_cast<int (*)()>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
    std::mutex mutex;
    int holders = 0;
    int before = 0;
    Blas() {
      if (!set || !get) set = nullptr;
    }
  };
  static Blas& blas() {
    static Blas b;
    return b;
  }
  bool held_ = false;
};

}  // namespace cutfold::detail
