// Progress: the one way a stage tells its caller what it is doing.
#pragma once

#include <functional>
#include <string>

namespace cutfold {

// Called with one line per stage, round or kept iterate (no newline); may
// be empty. Stages that call stages below them pass it down, prefixed.
using Progress = std::function<void(const std::string& line)>;

// `progress` with `prefix` before each line; empty when `progress` is.
inline Progress prefixed(const Progress& progress, std::string prefix) {
  if (!progress) return {};
  return [progress, prefix = std::move(prefix)](const std::string& line) { progress(prefix + line); };
}

// What an application run (texture, patch) is told by its caller
// beside the options that decide the map: whom to tell what it is doing,
// and what the caller measured before the run began.
struct RunContext {
  Progress progress;     // one line per stage, round and kept iterate; may be empty
  double load_ms = 0;    // the caller's time reading the input, reported in the run's timings
};

}  // namespace cutfold
