// `cutfold batch`: each input runs in a child process of this executable
// (so a crash or a runaway input costs that input alone), N at a time; its
// outcome is appended to DIR/results.jsonl as one JSON line as soon as it
// finishes, which is what makes the run resumable.
#include "batch.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <numeric>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "cutfold/error.hpp"
#include "cutfold/mesh/soup.hpp"

namespace cutfold::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Input {
  std::size_t index = 0;  // 1-based, among the list's inputs
  std::string file;
};

struct Running {
  Input input;
  fs::path dir;  // its folder: stdout.txt, stderr.txt and (texture) the outputs
  Clock::time_point start;
};

std::string folder_name(const Input& in) {
  std::string stem = fs::path(in.file).stem().string();
  for (char& c : stem)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
  return std::to_string(in.index) + "-" + stem.substr(0, 80);
}

std::string read_text(const fs::path& p, std::size_t max = 1 << 20) {
  std::ifstream f(p, std::ios::binary);
  std::string s(max, '\0');
  f.read(s.data(), static_cast<std::streamsize>(max));
  s.resize(static_cast<std::size_t>(f.gcount()));
  return s;
}

// The error line a failing run printed: "cutfold: error (KIND): message".
void parse_error(const std::string& err, nlohmann::json& j) {
  const auto at = err.rfind("cutfold: error (");
  if (at == std::string::npos) return;
  const auto close = err.find("): ", at);
  if (close == std::string::npos) return;
  j["error_kind"] = err.substr(at + 16, close - at - 16);
  const auto end = err.find('\n', close);
  j["message"] = quote_input(err.substr(close + 3, end == std::string::npos ? std::string::npos : end - close - 3), 300);
}

// The main measures of a "quality" object (the certificate's, or certify
// --quality's), when there is one.
void quality_summary(const nlohmann::json& from, nlohmann::json& j) {
  if (!from.contains("quality") || !from["quality"].is_object()) return;
  const auto& q = from["quality"];
  j["quality"] = {{"l2_stretch", q.value("l2_stretch", nlohmann::json())},
                  {"linf_stretch", q.value("linf_stretch", nlohmann::json())},
                  {"area_distortion", q.value("area_distortion", nlohmann::json())},
                  {"starved_share", q.value("starved_share", nlohmann::json())},
                  {"faces_below_texel", q.value("faces_below_texel", nlohmann::json())}};
}

// What a finished run says: the certificate's summary (texture), the
// verdict (certify), the topology (info).
void summarize(const BatchArgs& a, const Running& r, nlohmann::json& j) {
  if (a.command == "texture") {
    const fs::path cert = r.dir / (fs::path(r.input.file).stem().string() + ".certificate.json");
    std::ifstream f(cert);
    const nlohmann::json c = nlohmann::json::parse(f, nullptr, false);
    if (c.is_discarded() || !c.is_object()) return;
    if (c.contains("atlas") && c["atlas"].is_object()) {  // with --args "--charts ..."
      const auto& at = c["atlas"];
      j["certificate"] = {{"atlas_certified", at.value("certified", false)},
                          {"injective", c.value("injective", false)},
                          {"charts", at.value("charts", 0)},
                          {"coverage", at.value("coverage", 0.0)},
                          {"seam_length_over_sqrt_area", at.value("seam_length_over_sqrt_area", 0.0)},
                          {"gutter_held", c.contains("gutter") ? c["gutter"].value("held", false) : false},
                          {"float32_injective", c.contains("float32") ? c["float32"].value("injective", false) : false}};
      quality_summary(c, j);
      j["outputs"] = r.dir.string();
      return;
    }
    j["certificate"] = {{"bijective", c.value("bijective", false)},
                        {"arithmetic", c.value("arithmetic", "")},
                        {"faces", c.value("faces_checked", 0)},
                        {"doubles_bijective", c.value("obj_doubles_bijective", false)},
                        {"float32_bijective", c.value("float32_bijective", false)},
                        {"drawing", c.contains("drawing") ? c["drawing"].value("method", "") : ""}};
    quality_summary(c, j);
    j["outputs"] = r.dir.string();
    return;
  }
  const nlohmann::json out = nlohmann::json::parse(read_text(r.dir / "stdout.txt"), nullptr, false);
  if (out.is_discarded() || !out.is_object()) return;
  if (a.command == "certify") {
    j["certificate"] = {{"injective", out.value("injective", false)},
                        {"arithmetic", out.value("arithmetic", "")},
                        {"faces", out.value("faces", 0)},
                        {"flipped", out.value("flipped", 0)},
                        {"overlapping_pairs", out.value("overlapping_pairs", 0)}};
    if (out.contains("gutter") && out["gutter"].is_object())  // with --args "--gutter G"
      j["certificate"]["gutter"] = {{"held", out["gutter"].value("held", false)},
                                    {"close_pairs", out["gutter"].value("close_pairs", 0)},
                                    {"closest_texels", out["gutter"].value("closest_texels", nlohmann::json())}};
    quality_summary(out, j);  // with --args "--quality"
  } else {
    j["info"] = {{"vertices", out.value("vertices", 0)},     {"faces", out.value("faces", 0)},
                 {"genus", out.value("genus", nlohmann::json())}, {"components", out.value("components", 0)},
                 {"boundary_loops", out.value("boundary_loops", 0)}, {"closed", out.value("closed", false)}};
  }
}

// In a forked child: becomes `self argv[1..]`, or exits 127 (not started).
[[noreturn]] void exec_self(const std::string& self, std::vector<std::string>& argv) {
  std::vector<char*> cargv;
  for (auto& w : argv) cargv.push_back(w.data());
  cargv.push_back(nullptr);
  execv(self.c_str(), cargv.data());
  _exit(127);
}

pid_t launch(const BatchArgs& a, const Running& r) {
  std::vector<std::string> argv{a.self, a.command, r.input.file};
  if (a.command == "texture") {
    argv.push_back("--out");
    argv.push_back(r.dir.string());
  } else {
    argv.push_back("--json");
  }
  argv.insert(argv.end(), a.args.begin(), a.args.end());
  // Parallel runs already fill the cores: one thread each, unless asked.
  if (a.command == "texture" && a.jobs > 1 && std::find(a.args.begin(), a.args.end(), "--threads") == a.args.end()) {
    argv.push_back("--threads");
    argv.push_back("1");
  }
  const std::string out = (r.dir / "stdout.txt").string(), err = (r.dir / "stderr.txt").string();
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw IoError("batch: cannot start a process: " + std::string(std::strerror(errno)));
  if (pid == 0) {
    // A run dies with the batch, however the batch ends (kill -9 included):
    // the kernel sends it SIGKILL when its parent goes; if the parent went
    // before this line, it is gone already.
    if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || getppid() != parent) _exit(127);
    const int o = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = open("/dev/null", O_RDONLY);
    if (o < 0 || e < 0 || in < 0) _exit(127);
    dup2(in, 0);
    dup2(o, 1);
    dup2(e, 2);
    exec_self(a.self, argv);
  }
  return pid;
}

// Runs `self command input args --parse-only` and returns its exit code
// and its error line (empty when it parsed).
std::pair<int, std::string> parse_only(const BatchArgs& a) {
  std::vector<std::string> argv{a.self, a.command, "input"};
  if (a.command == "texture") argv.insert(argv.end(), {"--out", "out"});
  argv.insert(argv.end(), a.args.begin(), a.args.end());
  argv.push_back("--parse-only");
  int fd[2];
  if (pipe(fd) != 0) throw IoError("batch: cannot make a pipe: " + std::string(std::strerror(errno)));
  const pid_t pid = fork();
  if (pid < 0) throw IoError("batch: cannot start a process: " + std::string(std::strerror(errno)));
  if (pid == 0) {
    const int in = open("/dev/null", O_RDWR);
    if (in < 0) _exit(127);
    dup2(in, 0);
    dup2(in, 1);
    dup2(fd[1], 2);
    close(fd[0]);
    exec_self(a.self, argv);
  }
  close(fd[1]);
  std::string err;
  char buf[4096];
  for (ssize_t got; (got = read(fd[0], buf, sizeof buf)) != 0;) {
    if (got < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (err.size() < (1u << 16)) err.append(buf, static_cast<std::size_t>(got));
  }
  close(fd[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  const auto at = err.find("cutfold: error (");
  std::string line = at == std::string::npos ? err : err.substr(at);
  if (const auto nl = line.find('\n'); nl != std::string::npos) line.resize(nl);
  if (const auto close = line.find("): "); line.rfind("cutfold: error (", 0) == 0 && close != std::string::npos)
    line = line.substr(close + 3);
  return {code, line};
}

// The --args as a results.jsonl line records them.
nlohmann::json args_json(const BatchArgs& a) { return nlohmann::json(a.args); }

}  // namespace

std::vector<std::pair<std::size_t, std::string>> list_inputs(const std::string& text, int shard, int shards) {
  std::vector<std::pair<std::size_t, std::string>> inputs;
  std::istringstream list(text);
  std::string line;
  std::size_t n = 0;
  while (std::getline(list, line)) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
    std::size_t b = 0;
    while (b < line.size() && (line[b] == ' ' || line[b] == '\t')) ++b;
    line = line.substr(b);
    if (line.empty() || line[0] == '#') continue;
    ++n;
    if (n >= static_cast<std::size_t>(shard) &&
        (n - static_cast<std::size_t>(shard)) % static_cast<std::size_t>(shards) == 0)
      inputs.push_back({n, line});
  }
  return inputs;
}

std::set<std::pair<std::size_t, std::string>> done_inputs(const std::string& text, const std::string& results,
                                                          const std::string& command,
                                                          const std::vector<std::string>& args) {
  // A resume is of the same runs: a line of another command or other --args
  // (no "args": a line of a batch run without them) refuses the resume.
  std::set<std::pair<std::size_t, std::string>> done;
  std::istringstream prev(text);
  std::string line;
  std::size_t number = 0;
  const nlohmann::json mine(args);
  while (std::getline(prev, line)) {
    ++number;
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (!(j.is_object() && j.contains("index") && j.contains("file") && j["index"].is_number_unsigned() &&
          j["file"].is_string()))
      continue;
    const nlohmann::json c = j.contains("command") ? j["command"] : nlohmann::json("");
    const std::string theirs = c.is_string() ? c.get<std::string>() : c.dump();
    const nlohmann::json their_args = j.contains("args") ? j["args"] : nlohmann::json::array();
    if (theirs != command || their_args != mine)
      throw UsageError("batch: " + quote_input(results) + ":" + std::to_string(number) + " is a run of " +
                       quote_input(theirs + (their_args.empty() ? "" : " " + their_args.dump()), 120) +
                       ", not of this batch's " + quote_input(command + (mine.empty() ? "" : " " + mine.dump()), 120) +
                       ": resume with the same --command and --args, or use another --out");
    done.insert({j["index"].get<std::size_t>(), j["file"].get<std::string>()});
  }
  return done;
}

bool parse_shard(const std::string& text, int& k, int& n) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) return false;
  auto whole = [](const std::string& w, int& out) {
    if (w.empty() || w.size() > 9 || !std::all_of(w.begin(), w.end(), [](char c) { return c >= '0' && c <= '9'; }))
      return false;
    out = std::stoi(w);
    return true;
  };
  int kk = 0, nn = 0;
  if (!whole(text.substr(0, slash), kk) || !whole(text.substr(slash + 1), nn) || kk < 1 || kk > nn) return false;
  k = kk;
  n = nn;
  return true;
}

// Refuses, before any run, options no run could honour: --jobs, --shard,
// --command, and --args (checked by running the command once with them).
void check_batch_args(const BatchArgs& a) {
  if (a.jobs < 1 || a.jobs > 256) throw UsageError("batch: --jobs " + std::to_string(a.jobs) + " is outside 1 .. 256");
  if (a.shards < 1 || a.shard < 1 || a.shard > a.shards)
    throw UsageError("batch: --shard " + std::to_string(a.shard) + "/" + std::to_string(a.shards) +
                     " is not K/N with 1 <= K <= N");
  if (a.command != "texture" && a.command != "certify" && a.command != "info")
    throw UsageError("batch: --command " + quote_input(a.command) + " is not texture, certify or info");
  // The runs' options, checked once before any run (each would refuse them).
  if (const auto [code, line] = parse_only(a); code != 0)
    throw UsageError("batch: --args " + quote_input(std::accumulate(a.args.begin(), a.args.end(), std::string(),
                                                                   [](std::string s, const std::string& w) {
                                                                     return s.empty() ? w : s + " " + w;
                                                                   }),
                                                   200) +
                     " are refused by " + a.command + ": " + (line.empty() ? "exit " + std::to_string(code) : line));
}

// The list's inputs of this shard, with their line numbers.
std::vector<Input> read_list(const BatchArgs& a) {
  std::error_code ec;
  if (fs::is_directory(a.list, ec)) throw IoError("batch: " + quote_input(a.list) + " is a directory, not a list", {a.list});
  require_regular_file(a.list);  // a device or a pipe never ends
  std::ifstream list_file(a.list, std::ios::binary);
  if (!list_file) throw IoError("batch: cannot read the list " + quote_input(a.list), {a.list});
  const std::string list_text((std::istreambuf_iterator<char>(list_file)), std::istreambuf_iterator<char>());
  std::vector<Input> inputs;
  for (auto& [index, file] : list_inputs(list_text, a.shard, a.shards)) inputs.push_back({index, std::move(file)});
  return inputs;
}

// The inputs not done yet: those without a line in `results` (a torn last
// line, from a run killed while appending, is cut off first, so it cannot
// swallow the first new line; its input runs again).
std::vector<Input> pending_inputs(const BatchArgs& a, const std::vector<Input>& inputs, const fs::path& results) {
  std::ifstream prev(results, std::ios::binary);  // no file yet: no text
  const std::string text((std::istreambuf_iterator<char>(prev)), std::istreambuf_iterator<char>());
  const std::set<std::pair<std::size_t, std::string>> done = done_inputs(text, results.string(), a.command, a.args);
  std::vector<Input> pending;
  for (const Input& in : inputs)
    if (!done.count({in.index, in.file})) pending.push_back(in);
  if (!text.empty() && text.back() != '\n') {
    std::error_code ec;
    const auto nl = text.rfind('\n');
    fs::resize_file(results, nl == std::string::npos ? 0 : nl + 1, ec);
    if (ec) throw IoError("batch: cannot cut the torn last line of " + quote_input(results.string()) + ": " +
                              ec.message(), {results.string()});
    std::cerr << "cutfold: note: the last line of " << results.string() << " was torn (a run was stopped while "
              << "writing it); it was cut off and its input runs again\n";
  }
  return pending;
}

// The results line of a finished run: exit code or signal, status, time,
// peak memory, the error parsed from its stderr, the summary of its outputs.
nlohmann::json result_line(const BatchArgs& a, const Running& r, int status, const rusage& ru) {
  const double seconds = std::chrono::duration<double>(Clock::now() - r.start).count();
  nlohmann::json j{{"index", r.input.index}, {"file", r.input.file}, {"command", a.command},
                   {"args", args_json(a)}, {"seconds", seconds}, {"peak_mb", static_cast<double>(ru.ru_maxrss) / 1024.0}};
  if (WIFEXITED(status)) {
    const int code = WEXITSTATUS(status);
    j["exit_code"] = code;
    j["status"] = code == 0 ? "ok" : code == 127 ? "not-started" : "error";
    if (code != 0) parse_error(read_text(r.dir / "stderr.txt"), j);
  } else {
    const int sig = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
    const bool timed_out = a.timeout > 0 && sig == SIGKILL && seconds >= a.timeout;
    j["status"] = timed_out ? "timeout" : "crashed";
    j["signal"] = sig;
  }
  summarize(a, r, j);
  return j;
}

// The summary, over every line of results.jsonl.
void print_summary(const BatchArgs& a, const fs::path& results, std::size_t inputs, std::size_t pending,
                   std::size_t finished) {
  std::string line;
  std::map<std::string, std::size_t> by_status, by_kind;
  std::vector<std::pair<double, std::string>> slowest;
  std::size_t lines = 0;
  {
    std::ifstream all(results);
    while (std::getline(all, line)) {
      const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
      if (!j.is_object()) continue;
      ++lines;
      ++by_status[j.value("status", "?")];
      if (j.contains("error_kind")) ++by_kind[j.value("error_kind", "?")];
      slowest.push_back({j.value("seconds", 0.0), j.value("file", "")});
    }
  }
  std::sort(slowest.rbegin(), slowest.rend());
  std::cout << "batch: " << inputs << " inputs in this shard (" << a.shard << "/" << a.shards << "), "
            << inputs - pending << " already done, " << finished << " run now; " << results.string()
            << " holds " << lines << " lines\n";
  for (const auto& [s, c] : by_status) std::cout << "  status " << s << ": " << c << "\n";
  for (const auto& [k, c] : by_kind) std::cout << "  error " << k << ": " << c << "\n";
  for (std::size_t i = 0; i < std::min<std::size_t>(5, slowest.size()); ++i)
    std::cout << "  slow: " << slowest[i].second << " " << slowest[i].first << " s\n";
}

int run_batch(const BatchArgs& a) {
  check_batch_args(a);
  const std::vector<Input> inputs = read_list(a);
  std::error_code ec;
  fs::create_directories(fs::path(a.out) / "runs", ec);
  if (ec) throw IoError("batch: cannot create " + quote_input(a.out) + ": " + ec.message(), {a.out});
  const fs::path results = fs::path(a.out) / "results.jsonl";
  const std::vector<Input> pending = pending_inputs(a, inputs, results);
  std::ofstream sink(results, std::ios::app);
  if (!sink) throw IoError("batch: cannot append to " + quote_input(results.string()), {results.string()});
  const bool tty = isatty(STDERR_FILENO);
  const auto t0 = Clock::now();
  std::map<pid_t, Running> running;
  std::size_t next = 0, finished = 0, failures = 0;
  auto progress = [&] {
    if (!tty) return;
    const double el = std::chrono::duration<double>(Clock::now() - t0).count();
    const double left = finished ? el / static_cast<double>(finished) * static_cast<double>(pending.size() - finished) : 0;
    std::cerr << "\r\033[K" << finished << " of " << pending.size() << " done, " << failures << " failed, "
              << static_cast<long>(el) << " s elapsed, about " << static_cast<long>(left) << " s left" << std::flush;
  };
  progress();
  while (next < pending.size() || !running.empty()) {
    while (next < pending.size() && static_cast<int>(running.size()) < a.jobs) {
      Running r{pending[next], fs::path(a.out) / "runs" / folder_name(pending[next]), Clock::now()};
      fs::create_directories(r.dir, ec);
      const pid_t pid = launch(a, r);
      running.emplace(pid, std::move(r));
      ++next;
    }
    int status = 0;
    rusage ru{};
    pid_t pid = wait4(-1, &status, a.timeout > 0 ? WNOHANG : 0, &ru);
    if (pid == 0) {
      for (auto& [p, r] : running)
        if (std::chrono::duration<double>(Clock::now() - r.start).count() > a.timeout) kill(p, SIGKILL);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw IoError("batch: waiting for a run failed: " + std::string(std::strerror(errno)));
    }
    auto it = running.find(pid);
    if (it == running.end()) continue;
    const Running r = std::move(it->second);
    running.erase(it);
    const nlohmann::json j = result_line(a, r, status, ru);
    if (j["status"] != "ok") ++failures;
    sink << j.dump() << "\n" << std::flush;
    ++finished;
    progress();
  }
  if (tty) std::cerr << "\r\033[K";
  print_summary(a, results, inputs.size(), pending.size(), finished);
  return 0;
}

}  // namespace cutfold::cli
