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
// with one, the second 3.1 s either way (docs/decisions.md, "BLAS").
//
// The BLAS is whatever libblas.so.3 Debian's alternatives chose; only
// OpenBLAS has these entry points, so they are looked up at run time and a
// reference BLAS (single-threaded anyway) is left alone. The thread count
// is the process's, as OpenBLAS keeps it: it is restored when the scope
// ends.
#pragma once

#include <dlfcn.h>

namespace cutfold::detail {

class OneBlasThread {
 public:
  OneBlasThread() {
    set_ = reinterpret_cast<Set>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
    auto get = reinterpret_cast<Get>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
    if (!set_ || !get) {
      set_ = nullptr;
      return;
    }
    before_ = get();
    if (before_ > 1) set_(1);
  }
  ~OneBlasThread() {
    if (set_ && before_ > 1) set_(before_);
  }
  OneBlasThread(const OneBlasThread&) = delete;
  OneBlasThread& operator=(const OneBlasThread&) = delete;

 private:
  using Set = void (*)(int);
  using Get = int (*)();
  Set set_ = nullptr;
  int before_ = 0;
};

}  // namespace cutfold::detail
