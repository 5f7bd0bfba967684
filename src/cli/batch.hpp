// `cutfold batch`: one command over every file of a list, N at a time, one
// JSON line per input in DIR/results.jsonl, resumable, shardable.
#pragma once

#include <cstddef>
#include <set>
#include <stdexcept>
#include <utility>
#include <string>
#include <vector>

namespace cutfold::cli {

struct BatchArgs {
  std::string list;           // one input path a line (blank lines and lines starting with # skipped)
  std::string out;            // DIR: results.jsonl, and per input (texture) its output folder
  std::string command = "texture";  // texture | certify | info
  std::vector<std::string> args;    // passed to each run after the input (e.g. --drawing tutte)
  int jobs = 1;
  int shard = 1, shards = 1;        // --shard K/N: inputs K, K + N, K + 2N, ... (1-based, in list order)
  double timeout = 0;               // seconds per input; 0: none
  std::string self;                 // this executable
};

// An option the command line gave that cannot be used: main prints it as
// "cutfold: error (usage): ..." and exits 2 (docs/exit-codes.md).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The inputs of shard K of N in a list's text: (1-based index among the
// list's inputs, path), lines trimmed, blank ones and those starting with
// # skipped.
std::vector<std::pair<std::size_t, std::string>> list_inputs(const std::string& text, int shard, int shards);

// The inputs results.jsonl's text (named `results` in messages) records as
// done, as (index, file); a torn or foreign line is skipped. Throws
// UsageError at the first recorded run of another command or other args.
std::set<std::pair<std::size_t, std::string>> done_inputs(const std::string& text, const std::string& results,
                                                          const std::string& command,
                                                          const std::vector<std::string>& args);

// "K/N" with whole numbers 1 <= K <= N (no sign, nothing else): true and
// K, N set; false otherwise.
bool parse_shard(const std::string& text, int& k, int& n);

// Runs the batch; returns the command's exit code (0 when every input ran,
// whatever its outcome). Before any input runs: throws UsageError for
// --jobs or --shard out of range, an unknown --command, --args the command
// refuses (checked by running it with --parse-only), or an --out folder
// whose results.jsonl holds runs of another command or other --args
// (a resume must be of the same runs); IoError for a list it cannot read.
int run_batch(const BatchArgs& a);

}  // namespace cutfold::cli
