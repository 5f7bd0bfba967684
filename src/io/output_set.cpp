#include "cutfold/io/output_set.hpp"

#include <stdlib.h>

#include <cerrno>
#include <cstring>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "cutfold/error.hpp"

namespace cutfold {
namespace fs = std::filesystem;

namespace {
// ".cutfold-NAME.XXXXXX" (mkdtemp's six letters or digits): a staging folder of NAME.
bool staging_of(const std::string& entry, const std::string& name) {
  const std::string prefix = ".cutfold-" + name + ".";
  if (entry.size() != prefix.size() + 6 || entry.compare(0, prefix.size(), prefix) != 0) return false;
  return std::all_of(entry.begin() + static_cast<std::ptrdiff_t>(prefix.size()), entry.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0; });
}
}  // namespace

// An earlier run's staging folder (proofs/output_commit.md): without a
// manifest its commit never began, and it is removed; with one, the commit
// is completed (rolled forward): the files of the old set still in place
// are moved aside when none of the new set has moved in yet (moving aside
// ends before moving in begins), then the new files still staged are moved
// in, the manifest's last name last, and the folder is removed.
void OutputSet::recover() {
  std::error_code ec;
  if (!fs::is_directory(dir_, ec)) return;
  std::vector<fs::path> found;
  for (const auto& e : fs::directory_iterator(dir_, ec))
    if (staging_of(e.path().filename().string(), name_) && e.is_directory(ec)) found.push_back(e.path());
  std::sort(found.begin(), found.end());
  auto say = [&](const std::string& s) {
    if (options_.notice) options_.notice(s);
  };
  for (const fs::path& st : found) {
    const fs::path manifest = st / ".commit", aside = st / ".replaced";
    std::ifstream m(manifest);
    if (!m) {
      if (fs::exists(aside, ec) && !fs::is_empty(aside, ec)) {
        say(st.string() + " holds files of an earlier run of " + name_ +
            " that a failed commit could not put back; it was left as it is");
        continue;
      }
      fs::remove_all(st, ec);
      say("removed " + st.string() + ", the staging folder of an earlier run of " + name_ +
          " stopped before its files were moved into place (the files of " + name_ + " are as that run found them)");
      continue;
    }
    std::vector<std::string> in;
    std::string last;
    for (std::string line; std::getline(m, line);) {
      if (line.rfind("in ", 0) == 0) in.push_back(line.substr(3));
      if (line.rfind("last ", 0) == 0) last = line.substr(5);
    }
    m.close();
    std::vector<std::string> pending;
    for (const auto& f : in)
      if (std::find(owned_.begin(), owned_.end(), f) != owned_.end() && fs::exists(fs::symlink_status(st / f, ec)))
        pending.push_back(f);
    if (pending.size() == in.size()) {
      fs::create_directory(aside, ec);
      for (const auto& f : owned_) {
        const fs::path p = final_path(f);
        if (fs::exists(fs::symlink_status(p, ec))) fs::rename(p, aside / f, ec);
      }
    }
    std::stable_partition(pending.begin(), pending.end(), [&](const std::string& f) { return f != last; });
    std::size_t moved = 0;
    for (const auto& f : pending) {
      fs::rename(st / f, final_path(f), ec);
      if (ec) throw IoError(final_path(f) + ": cannot complete the interrupted commit of an earlier run of " + name_ +
                                " (" + ec.message() + "); its files are in " + st.string(),
                            Location{final_path(f)});
      ++moved;
    }
    fs::remove_all(st, ec);
    say("completed the commit of an earlier run of " + name_ + " that was stopped while moving its files into place (" +
        std::to_string(moved) + " of its " + std::to_string(in.size()) + " files moved in now)");
  }
}

OutputSet::OutputSet(std::string dir, std::string name, std::vector<std::string> owned, OutputSetOptions options)
    : dir_(std::move(dir)), name_(std::move(name)), owned_(std::move(owned)), options_(std::move(options)) {
  std::error_code ec;
  const fs::file_status ds = fs::status(dir_, ec);
  if (fs::exists(ds) && !fs::is_directory(ds))
    throw IoError(dir_ + ": the output folder exists and is not a folder", Location{dir_});
  recover();
  for (const auto& file : owned_) {
    const std::string p = final_path(file);
    const fs::file_status st = fs::symlink_status(p, ec);
    if (!fs::exists(st)) continue;
    if (!fs::is_regular_file(st) && !fs::is_symlink(st))
      throw IoError(p + ": exists and is not a regular file (" +
                        std::string(fs::is_directory(st) ? "a folder" : "a special file") +
                        "); cutfold replaces only files, so nothing was written",
                    Location{p});
    for (const auto& in : options_.inputs) {
      std::error_code e2;
      if (!in.empty() && fs::exists(in, e2) && fs::exists(p, e2) && fs::equivalent(p, in, e2) && !e2)
        throw IoError(p + ": is the input file " + in + "; choose another output folder or name (nothing was written)",
                      Location{p});
    }
  }
  // The folder is written to before any work: an unwritable --out fails
  // now, not after the computation (commit() still checks every rename).
  ensure_staging();
}

std::string OutputSet::final_path(const std::string& file) const { return (fs::path(dir_) / file).string(); }

void OutputSet::ensure_staging() {
  if (!staging_.empty()) return;
  std::error_code ec;
  if (!fs::exists(dir_, ec)) {
    fs::create_directories(dir_, ec);
    created_dir_ = !ec;
  }
  if (ec || !fs::is_directory(dir_))
    throw IoError(dir_ + ": cannot create the output folder (" + ec.message() + ")", Location{dir_});
  std::string tmpl = (fs::path(dir_) / (".cutfold-" + name_ + ".XXXXXX")).string();
  if (!::mkdtemp(tmpl.data()))
    throw IoError(dir_ + ": cannot write in the output folder (" + std::string(std::strerror(errno)) +
                      "); nothing was computed or written",
                  Location{dir_});
  staging_ = tmpl;
}

std::string OutputSet::stage(const std::string& file) {
  if (std::find(owned_.begin(), owned_.end(), file) == owned_.end())
    throw InternalError("OutputSet::stage: '" + file + "' is not one of the run's files");
  ensure_staging();
  if (std::find(staged_.begin(), staged_.end(), file) == staged_.end()) staged_.push_back(file);
  return (fs::path(staging_) / file).string();
}

void OutputSet::commit(const std::string& last) {
  ensure_staging();
  const fs::path aside = fs::path(staging_) / ".replaced";
  std::vector<std::pair<fs::path, fs::path>> done;  // renames made, from -> to
  auto move = [&](const fs::path& from, const fs::path& to, const std::string& step) {
    if (options_.before_rename) options_.before_rename(step);
    std::error_code ec;
    fs::rename(from, to, ec);
    if (ec) throw IoError(to.string() + ": cannot move into place (" + ec.message() + ")", Location{to.string()});
    done.emplace_back(from, to);
  };
  // The certificate first when moving aside, last when moving in.
  std::vector<std::string> out_order = owned_;
  std::stable_partition(out_order.begin(), out_order.end(), [&](const std::string& f) { return f == last; });
  std::vector<std::string> in_order;
  for (const auto& f : staged_)
    if (f != last) in_order.push_back(f);
  if (std::find(staged_.begin(), staged_.end(), last) != staged_.end()) in_order.push_back(last);
  // The manifest, made whole by a rename before anything moves: with it a
  // later run can complete this commit if the process stops midway.
  const fs::path manifest = fs::path(staging_) / ".commit";
  {
    const fs::path tmp = fs::path(staging_) / ".commit.tmp";
    std::ofstream m(tmp);
    m << "cutfold-commit 1\nlast " << last << "\n";
    for (const auto& f : in_order) m << "in " << f << "\n";
    m.close();
    std::error_code ec;
    if (!m) throw IoError(tmp.string() + ": cannot write the commit's manifest", Location{tmp.string()});
    fs::rename(tmp, manifest, ec);
    if (ec) throw IoError(manifest.string() + ": cannot write the commit's manifest (" + ec.message() + ")",
                          Location{manifest.string()});
  }
  try {
    std::error_code ec;
    fs::create_directory(aside, ec);
    if (ec) throw IoError(staging_ + ": cannot create a folder inside it (" + ec.message() + ")", Location{staging_});
    for (const auto& f : out_order) {
      const fs::path p = final_path(f);
      if (fs::exists(fs::symlink_status(p, ec))) move(p, aside / f, "move aside " + f);
    }
    for (const auto& f : in_order) move(fs::path(staging_) / f, final_path(f), "move in " + f);
  } catch (const Error& e) {
    // Rolled back, not forward: a later run must not complete this commit.
    std::error_code mec;
    fs::remove(manifest, mec);
    std::string rollback;
    for (auto it = done.rbegin(); it != done.rend(); ++it) {
      std::error_code ec;
      fs::rename(it->second, it->first, ec);
      if (ec) rollback += " " + it->second.string() + " could not be restored (" + ec.message() + ");";
    }
    if (!rollback.empty()) {
      keep_staging_ = true;  // it holds files that could not be put back
      rollback += " what was moved aside is in " + staging_;
    }
    throw IoError(std::string(e.what()) +
                      (rollback.empty() ? "; the folder is as it was before the run" : ";" + rollback),
                  e.where());
  }
  committed_ = true;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

OutputSet::~OutputSet() {
  std::error_code ec;
  if (!staging_.empty() && !committed_ && !keep_staging_) fs::remove_all(staging_, ec);
  if (created_dir_ && !committed_) fs::remove(dir_, ec);  // only if still empty
}

}  // namespace cutfold
