// The bad-input corpus runner (docs/robustness.md). Reads tests/corpus/cases.txt, runs one case
// (--case NAME) or all of them, and checks for each: the exit code, that the process was not
// killed by a signal or a timeout (a hang is a failure), the exact standard error (and, where the
// case says so, lines of standard output), and that no file was left behind in the case's fresh
// working directory (the only files allowed there are the ones the case copied in, unchanged,
// and the ones it says it creates).
//
//   corpus_runner --mfverify PATH --manifest cases.txt --corpus DIR --plugins DIR --work DIR
//                 [--case NAME] [--timeout SECONDS] [--list]
//
// Manifest format (one block per case; '#' lines and blank lines between keys are ignored):
//
//   [case NAME]
//   run = ARGS...           the mfverify arguments, split like a shell: blanks separate, '...'
//                           and "..." group (no expansion), \ escapes the next character
//   exit = N                the expected exit code
//   stderr = LINE           one line of the exact expected standard error (repeat for several
//                           lines, in order); no stderr key: standard error must be empty
//   stdout_line = LINE      a line that must appear (exactly, as a whole line) in standard output
//   copy = FILE             copies @CORPUS@/FILE into the working directory before the run (it
//                           must still be there, unchanged, afterwards)
//   creates = FILE          a file the run is expected to leave in the working directory
//
// Placeholders in run, stderr, stdout_line: @CORPUS@ (the corpus directory), @TMP@ (the case's
// working directory, emptied before the run; also the current directory of the run),
// @PLUGINS@ (the directory of the corpus plugins built by CMake).
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace fs = std::filesystem;

namespace {

struct Case {
  std::string name;
  long line = 0;
  std::string run;
  int exit = -1;
  bool has_stderr = false;
  std::vector<std::string> stderr_lines, stdout_lines, copies, creates;
};

[[noreturn]] void die(const std::string& what) {
  std::cerr << "corpus_runner: " << what << "\n";
  std::exit(2);
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<Case> read_manifest(const std::string& path) {
  std::ifstream in(path);
  if (!in) die(path + ": cannot read");
  std::vector<Case> cases;
  std::set<std::string> names;
  std::string line;
  long number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const auto where = path + ":" + std::to_string(number) + ": ";
    if (line.rfind("[case ", 0) == 0) {
      if (line.back() != ']') die(where + "expected [case NAME]");
      Case c;
      c.name = line.substr(6, line.size() - 7);
      c.line = number;
      if (c.name.empty() || c.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
        die(where + "case names are lower-case letters, digits and '_'");
      if (!names.insert(c.name).second) die(where + "duplicate case '" + c.name + "'");
      cases.push_back(c);
      continue;
    }
    if (cases.empty()) die(where + "a key before the first [case NAME]");
    const auto eq = line.find(" = ");
    if (eq == std::string::npos) die(where + "expected 'key = value'");
    const std::string key = line.substr(0, eq), value = line.substr(eq + 3);
    Case& c = cases.back();
    if (key == "run") c.run = value;
    else if (key == "exit") c.exit = std::stoi(value);
    else if (key == "stderr") {
      c.has_stderr = true;
      c.stderr_lines.push_back(value);
    } else if (key == "stdout_line") c.stdout_lines.push_back(value);
    else if (key == "copy") c.copies.push_back(value);
    else if (key == "creates") c.creates.push_back(value);
    else die(where + "unknown key '" + key + "'");
  }
  for (const auto& c : cases) {
    if (c.run.empty()) die(path + ":" + std::to_string(c.line) + ": case '" + c.name + "' has no run");
    if (c.exit < 0) die(path + ":" + std::to_string(c.line) + ": case '" + c.name + "' has no exit");
  }
  return cases;
}

std::string substitute(std::string s, const std::map<std::string, std::string>& vars) {
  for (const auto& [k, v] : vars)
    for (std::size_t p = s.find(k); p != std::string::npos; p = s.find(k, p + v.size())) s.replace(p, k.size(), v);
  return s;
}

std::vector<std::string> split_args(const std::string& s, const std::string& where) {
  std::vector<std::string> out;
  std::string cur;
  bool in_word = false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == ' ' || c == '\t') {
      if (in_word) out.push_back(cur);
      cur.clear();
      in_word = false;
    } else if (c == '\'' || c == '"') {
      const auto end = s.find(c, i + 1);
      if (end == std::string::npos) die(where + ": unterminated quote");
      cur += s.substr(i + 1, end - i - 1);
      i = end;
      in_word = true;
    } else if (c == '\\' && i + 1 < s.size()) {
      cur += s[++i];
      in_word = true;
    } else {
      cur += c;
      in_word = true;
    }
  }
  if (in_word) out.push_back(cur);
  return out;
}

struct Outcome {
  bool timed_out = false;
  int status = 0;
};

Outcome run_process(const std::vector<std::string>& args, const fs::path& cwd, const fs::path& out, const fs::path& err,
                    double timeout) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawnattr_t attr;
  posix_spawn_file_actions_init(&actions);
  posix_spawnattr_init(&attr);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  // The run's current directory is its working directory: spawn from there.
  const fs::path here = fs::current_path();
  fs::current_path(cwd);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, &attr, argv.data(), environ);
  fs::current_path(here);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) die(std::string("cannot start ") + args[0] + ": " + std::strerror(rc));
  Outcome o;
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    siginfo_t info{};
    const int w = waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT);
    if (w == 0 && info.si_pid == pid) break;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > timeout) {
      o.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(-pid, SIGKILL);  // its process group: on a timeout, and anything it left running
  while (waitpid(pid, &o.status, 0) < 0 && errno == EINTR) {
  }
  return o;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string l;
  while (std::getline(in, l)) out.push_back(l);
  return out;
}

/// Every file under dir, relative to it.
std::set<std::string> files_under(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    out.insert(fs::relative(e.path(), dir).string() + (e.is_directory() ? "/" : ""));
  return out;
}

/// Runs one case; returns the failures (empty: passed).
std::string run_case(const Case& c, const std::string& mfverify, const std::string& corpus, const std::string& plugins,
                     const fs::path& work, double timeout) {
  const fs::path tmp = fs::absolute(work / c.name), logs = fs::absolute(work / (c.name + ".logs"));
  fs::remove_all(tmp);
  fs::remove_all(logs);
  fs::create_directories(tmp);
  fs::create_directories(logs);
  const std::map<std::string, std::string> vars{{"@CORPUS@", corpus}, {"@TMP@", tmp.string()}, {"@PLUGINS@", plugins}};
  std::map<std::string, std::string> copied;
  for (const auto& f : c.copies) {
    const fs::path src = fs::path(corpus) / f, dst = tmp / fs::path(f).filename();
    fs::copy_file(src, dst);
    copied[dst.filename().string()] = read_all(dst);
  }
  auto args = split_args(substitute(c.run, vars), "case " + c.name);
  args.insert(args.begin(), mfverify);
  const auto o = run_process(args, tmp, logs / "stdout", logs / "stderr", timeout);
  const std::string out = read_all(logs / "stdout"), err = read_all(logs / "stderr");
  std::string fail;
  if (o.timed_out) fail += "did not finish within " + std::to_string(timeout) + " s (a hang) and was killed\n";
  else if (WIFSIGNALED(o.status)) fail += "killed by signal " + std::to_string(WTERMSIG(o.status)) + " (a crash)\n";
  else if (WEXITSTATUS(o.status) != c.exit)
    fail += "exit code " + std::to_string(WEXITSTATUS(o.status)) + ", expected " + std::to_string(c.exit) + "\n";
  std::string want_err;
  for (const auto& l : c.stderr_lines) want_err += substitute(l, vars) + "\n";
  if (err != want_err) fail += "standard error differs:\n--- expected:\n" + want_err + "--- got:\n" + err + "---\n";
  const auto out_lines = lines_of(out);
  for (const auto& l : c.stdout_lines) {
    const std::string want = substitute(l, vars);
    if (std::find(out_lines.begin(), out_lines.end(), want) == out_lines.end())
      fail += "standard output has no line:\n" + want + "\n";
  }
  std::set<std::string> allowed;
  for (const auto& [name, content] : copied) {
    allowed.insert(name);
    if (!fs::exists(tmp / name)) fail += "the input " + name + " was removed\n";
    else if (read_all(tmp / name) != content) fail += "the input " + name + " was modified\n";
  }
  for (const auto& f : c.creates) {
    allowed.insert(f);
    if (!fs::exists(tmp / f)) fail += "expected output file not created: " + f + "\n";
  }
  for (const auto& f : files_under(tmp))
    if (!allowed.count(f)) fail += "file left behind: " + f + "\n";
  if (!fail.empty()) {
    std::string cmd;
    for (const auto& a : args) cmd += (cmd.empty() ? "" : " ") + ("'" + a + "'");
    fail += "--- command (in " + tmp.string() + "): " + cmd + "\n--- stdout:\n" + out;
  } else {
    fs::remove_all(tmp);
    fs::remove_all(logs);
  }
  return fail;
}

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, std::string> opt;
  bool list = false;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--list") list = true;
    else if (a.rfind("--", 0) == 0 && k + 1 < argc) opt[a] = argv[++k];
    else die("unexpected argument '" + a + "'");
  }
  for (const char* need : {"--manifest"})
    if (!opt.count(need)) die(std::string("missing ") + need);
  const auto cases = read_manifest(opt["--manifest"]);
  if (list) {
    for (const auto& c : cases) std::cout << c.name << "\n";
    return 0;
  }
  for (const char* need : {"--mfverify", "--corpus", "--work"})
    if (!opt.count(need)) die(std::string("missing ") + need);
  const double timeout = opt.count("--timeout") ? std::stod(opt["--timeout"]) : 20.0;
  const fs::path work = opt["--work"];
  fs::create_directories(work);
  int failed = 0, ran = 0;
  for (const auto& c : cases) {
    if (opt.count("--case") && c.name != opt["--case"]) continue;
    ++ran;
    const auto fail = run_case(c, opt["--mfverify"], fs::absolute(opt["--corpus"]).lexically_normal().string(),
                               opt.count("--plugins") ? opt["--plugins"] : "", work, timeout);
    if (fail.empty()) {
      std::cout << "ok   " << c.name << "\n";
    } else {
      ++failed;
      std::cout << "FAIL " << c.name << " (" << opt["--manifest"] << ":" << c.line << ")\n" << fail << "\n";
    }
  }
  if (ran == 0) die("no case named '" + opt["--case"] + "'");
  std::cout << ran - failed << " of " << ran << " corpus cases pass\n";
  return failed ? 1 : 0;
}
