// libFuzzer entry points (clang, -DCUTFOLD_FUZZ=ON): one binary per kind,
// chosen by CUTFOLD_FUZZ_KIND at compile time. A fault aborts, which is how
// libFuzzer records it.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_one.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string fault =
      fuzz::run_one(static_cast<fuzz::Kind>(CUTFOLD_FUZZ_KIND), std::string(reinterpret_cast<const char*>(data), size));
  if (!fault.empty()) {
    std::fprintf(stderr, "cutfold fuzz: %s\n", fault.c_str());
    std::abort();
  }
  return 0;
}
