// All-or-nothing output: the files one run owns in one folder.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace cutfold {

struct OutputSetOptions {
  // Paths the run read (the mesh, a texture image, a side file): a target
  // that is one of them, after resolving links and relative paths, is
  // refused. Paths that do not exist are ignored.
  std::vector<std::string> inputs{};
  // Called with a description before every rename commit() makes; a test
  // throws from it to fail the commit at that step. Empty: nothing.
  std::function<void(const std::string& step)> before_rename{};
  // Told what the constructor did about an earlier run's staging folder
  // (completed its commit, or removed it); empty: nothing is said.
  std::function<void(const std::string& line)> notice{};
};

// A run's outputs: every file name the run may write for its NAME (`owned`)
// is replaced or removed together, so the folder never holds files of two
// runs side by side, and never half a run.
//
// The constructor first deals with an earlier run of NAME that stopped in
// `dir` (its hidden staging folder is there): a commit that had begun (its
// manifest written) is completed, anything else is removed, and
// options.notice is told (proofs/output_commit.md). It then checks every
// target before anything is written and throws IoError when a target is an
// input file, or exists and is not a regular file or a link (a directory,
// say); then it makes its staging folder, so a folder it cannot write to
// fails there, before any work. stage() gives the path, inside a fresh
// hidden folder in `dir`, to write a file to. commit() then, in this order:
// moves every existing owned file aside (the certificate first: an old
// certificate never sits beside a new map), moves the staged files into
// place with `last` (the certificate) last, and deletes what was moved
// aside. If any rename fails, the ones done are undone in reverse, the
// folder is as before, and IoError is thrown. Without commit() (an
// exception), the destructor removes the staged files, and `dir` itself if
// this object created it. Before it renames anything commit() writes a
// manifest of the new set; a process stopped during the renames leaves at
// worst the hidden folder `.cutfold-NAME.*` and a new map whose
// certificate is not yet in place (never an old certificate beside a new
// map), and the next OutputSet of NAME in `dir` completes that commit.
// Cost: O(number of files) renames, no copying.
class OutputSet {
 public:
  OutputSet(std::string dir, std::string name, std::vector<std::string> owned, OutputSetOptions options = {});
  ~OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  // The temporary path to write `file` (one of the owned names) to.
  // Throws InternalError for a name not owned, IoError if the hidden folder
  // cannot be made.
  std::string stage(const std::string& file);
  // `last`: the staged name moved into place last.
  void commit(const std::string& last);
  // dir/file: where a staged file ends up.
  std::string final_path(const std::string& file) const;
  const std::string& dir() const { return dir_; }

 private:
  void ensure_staging();
  void recover();
  std::string dir_, name_;
  std::vector<std::string> owned_;
  OutputSetOptions options_;
  std::string staging_;               // the hidden folder, once made
  std::vector<std::string> staged_;   // owned names written so far
  bool created_dir_ = false, committed_ = false, keep_staging_ = false;
};

}  // namespace cutfold
