// OutputSet: a run's files appear together or not at all, a failure at any
// rename leaves the folder exactly as it was, stale files of the same NAME
// go, and inputs and folders in the way are refused before anything is
// written. Judged by listing and reading the folder, not by OutputSet.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include "cutfold/error.hpp"
#include "cutfold/io/output_set.hpp"

using namespace cutfold;
namespace fs = std::filesystem;

namespace {

fs::path fresh(const std::string& tag) {
  fs::path d = fs::temp_directory_path() / ("cutfold-outset-" + std::to_string(::getpid()) + "-" + tag);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void put(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// Every entry of the folder (hidden ones included) and its content.
std::map<std::string, std::string> listing(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::string content = "<folder>";
    if (e.is_regular_file()) {
      std::ifstream in(e.path(), std::ios::binary);
      content.assign(std::istreambuf_iterator<char>(in), {});
    }
    out[e.path().filename().string()] = content;
  }
  return out;
}

const std::vector<std::string> kOwned = {"m.obj", "m.png", "m.exact-uv.txt", "m.certificate.json"};

// Stages m.obj, m.png and the certificate (no side file) and commits.
void run_new(const fs::path& dir, OutputSetOptions o) {
  OutputSet out(dir.string(), "m", kOwned, std::move(o));
  put(out.stage("m.obj"), "new obj");
  put(out.stage("m.png"), "new png");
  put(out.stage("m.certificate.json"), "new certificate");
  out.commit("m.certificate.json");
}

}  // namespace

TEST(OutputSet, ReplacesTheWholeSetAndRemovesStaleFiles) {
  fs::path dir = fresh("replace");
  put(dir / "m.obj", "old obj");
  put(dir / "m.exact-uv.txt", "old side file");
  put(dir / "m.certificate.json", "old certificate");
  put(dir / "other.obj", "not ours");
  run_new(dir, {});
  std::map<std::string, std::string> want = {{"m.obj", "new obj"},
                                             {"m.png", "new png"},
                                             {"m.certificate.json", "new certificate"},
                                             {"other.obj", "not ours"}};
  EXPECT_EQ(listing(dir), want);
  fs::remove_all(dir);
}

TEST(OutputSet, AFailureAtAnyRenameLeavesTheFolderAsItWas) {
  // Two old files to move aside and three new ones to move in: five
  // renames. Fail at each in turn.
  for (int fail_at = 0; fail_at < 5; ++fail_at) {
    SCOPED_TRACE("failing rename " + std::to_string(fail_at));
    fs::path dir = fresh("fail" + std::to_string(fail_at));
    put(dir / "m.obj", "old obj");
    put(dir / "m.certificate.json", "old certificate");
    const auto before = listing(dir);
    int step = 0;
    std::vector<std::string> steps;
    OutputSetOptions o;
    o.before_rename = [&](const std::string& what) {
      steps.push_back(what);
      if (step++ == fail_at) throw IoError("injected failure before " + what);
    };
    EXPECT_THROW(run_new(dir, o), IoError);
    EXPECT_EQ(listing(dir), before);
    if (fail_at == 0) {
      ASSERT_EQ(steps.size(), 1u);
      EXPECT_EQ(steps[0], "move aside m.certificate.json") << "the old certificate must leave first";
    }
    fs::remove_all(dir);
  }
  // And the order when nothing fails: the certificate out first, in last.
  fs::path dir = fresh("order");
  put(dir / "m.obj", "old obj");
  put(dir / "m.certificate.json", "old certificate");
  std::vector<std::string> steps;
  OutputSetOptions o;
  o.before_rename = [&](const std::string& what) { steps.push_back(what); };
  run_new(dir, o);
  ASSERT_EQ(steps.size(), 5u);
  EXPECT_EQ(steps.front(), "move aside m.certificate.json");
  EXPECT_EQ(steps.back(), "move in m.certificate.json");
  fs::remove_all(dir);
}

TEST(OutputSet, WithoutCommitNothingAppears) {
  fs::path parent = fresh("nocommit");
  fs::path dir = parent / "new-folder";
  {
    OutputSet out(dir.string(), "m", kOwned);
    put(out.stage("m.obj"), "half a run");
  }
  EXPECT_FALSE(fs::exists(dir)) << "a folder the run created must go when the run fails";
  fs::remove_all(parent);
}

TEST(OutputSet, RefusesAFolderInTheWayBeforeWriting) {
  fs::path dir = fresh("folder");
  fs::create_directory(dir / "m.certificate.json");
  put(dir / "m.obj", "old obj");
  const auto before = listing(dir);
  EXPECT_THROW(OutputSet(dir.string(), "m", kOwned), IoError);
  EXPECT_EQ(listing(dir), before);
  fs::remove_all(dir);
}

TEST(OutputSet, RefusesToOverwriteAnInputThroughLinksAndRelativePaths) {
  fs::path dir = fresh("input");
  put(dir / "m.obj", "the user's mesh");
  fs::create_directory_symlink(dir, dir.string() + "-link");
  const std::string input = (dir / "m.obj").string();
  for (const std::string& out : {dir.string(), dir.string() + "-link", (dir / ".." / dir.filename()).string()}) {
    SCOPED_TRACE(out);
    try {
      OutputSet set(out, "m", kOwned, OutputSetOptions{{input}, {}});
      ADD_FAILURE() << "the input was not protected";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("is the input file"), std::string::npos) << e.what();
    }
  }
  std::ifstream in(dir / "m.obj");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "the user's mesh");
  fs::remove(dir.string() + "-link");
  fs::remove_all(dir);
}
