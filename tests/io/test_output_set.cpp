// OutputSet: a run's files appear together or not at all, a failure at any
// rename leaves the folder exactly as it was, stale files of the same NAME
// go, and inputs and folders in the way are refused before anything is
// written. Judged by listing and reading the folder, not by OutputSet.
#include <gtest/gtest.h>
#include <sys/wait.h>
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

// A process stopped (no unwinding, no destructor) before each of the six
// renames (three old files aside, three new in), or after the last: the next OutputSet of the name completes the
// commit, says so, and leaves the new set alone in the folder, no hidden
// folder; stopped before its commit began, the old set stays as it was.
TEST(OutputSet, AnInterruptedCommitIsCompletedByTheNextRun) {
  for (int stop_at = -1; stop_at <= 6; ++stop_at) {
    SCOPED_TRACE("stopped before rename " + std::to_string(stop_at) + " (-1: before commit)");
    fs::path dir = fresh("stop" + std::to_string(stop_at + 1));
    put(dir / "m.obj", "old obj");
    put(dir / "m.exact-uv.txt", "old side file");
    put(dir / "m.certificate.json", "old certificate");
    const auto old = listing(dir);
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      int step = 0;
      OutputSetOptions o;
      o.before_rename = [&](const std::string&) {
        if (step++ == stop_at) _exit(0);
      };
      OutputSet out(dir.string(), "m", kOwned, o);
      put(out.stage("m.obj"), "new obj");
      put(out.stage("m.png"), "new png");
      put(out.stage("m.certificate.json"), "new certificate");
      if (stop_at == -1) _exit(0);
      out.commit("m.certificate.json");
      _exit(stop_at == 6 ? 0 : 3);
    }
    int status = 0;
    waitpid(child, &status, 0);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    if (stop_at >= 0 && stop_at < 6) {
      bool hidden = false;
      for (const auto& [name, content] : listing(dir)) hidden |= name.rfind(".cutfold-m.", 0) == 0;
      EXPECT_TRUE(hidden) << "the stopped commit left its staging folder";
    }
    std::vector<std::string> notes;
    OutputSetOptions o;
    o.notice = [&](const std::string& s) { notes.push_back(s); };
    { OutputSet next(dir.string(), "m", kOwned, o); }
    const auto now = listing(dir);
    if (stop_at == -1) {
      EXPECT_EQ(now, old) << "a commit that never began changes nothing";
      ASSERT_EQ(notes.size(), 1u);
      EXPECT_NE(notes[0].find("stopped before its files were moved into place"), std::string::npos) << notes[0];
    } else {
      const std::map<std::string, std::string> fresh_set = {
          {"m.obj", "new obj"}, {"m.png", "new png"}, {"m.certificate.json", "new certificate"}};
      EXPECT_EQ(now, fresh_set);
      EXPECT_EQ(notes.size(), stop_at < 6 ? 1u : 0u);
      if (!notes.empty()) {
        EXPECT_NE(notes[0].find("completed the commit"), std::string::npos) << notes[0];
      }
    }
    fs::remove_all(dir);
  }
}

// A name that extends another's (m and m.x) is not taken for it.
TEST(OutputSet, RecoveryTouchesOnlyItsOwnName) {
  fs::path dir = fresh("names");
  fs::create_directory(dir / ".cutfold-m.x.abcdef");
  put(dir / ".cutfold-m.x.abcdef" / "m.x.obj", "another name's");
  { OutputSet next(dir.string(), "m", kOwned); }
  EXPECT_TRUE(fs::exists(dir / ".cutfold-m.x.abcdef" / "m.x.obj"));
  fs::remove_all(dir);
}

// An --out that cannot be written fails in the constructor, before any work.
TEST(OutputSet, AnUnwritableFolderFailsBeforeAnyWork) {
  fs::path dir = fresh("unwritable");
  put(dir / "file", "a file where a folder would be");
  EXPECT_THROW(OutputSet((dir / "file" / "out").string(), "m", kOwned), IoError);
  EXPECT_THROW(OutputSet("/proc/cutfold-no-such-folder", "m", kOwned), IoError);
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
