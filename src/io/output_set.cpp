#include "cutfold/io/output_set.hpp"

#include <stdlib.h>

#include <algorithm>
#include <filesystem>
#include <system_error>

#include "cutfold/error.hpp"

namespace cutfold {
namespace fs = std::filesystem;

OutputSet::OutputSet(std::string dir, std::string name, std::vector<std::string> owned, OutputSetOptions options)
    : dir_(std::move(dir)), name_(std::move(name)), owned_(std::move(owned)), options_(std::move(options)) {
  std::error_code ec;
  const fs::file_status ds = fs::status(dir_, ec);
  if (fs::exists(ds) && !fs::is_directory(ds))
    throw IoError(dir_ + ": the output folder exists and is not a folder", Location{dir_});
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
  if (!::mkdtemp(tmpl.data())) throw IoError(dir_ + ": cannot create a staging folder inside it", Location{dir_});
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
