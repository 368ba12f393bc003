// bench_serve: per-request latency of `throwkit serve` (round trip over its stdin/stdout pipes, one
// request in flight at a time) against the per-process CLI (`throwkit plan --json`, one process
// per target, spawn to exit), on the same seeded targets of D4.5's experiment range
// (experiments::TargetStream). Prints median, p99 and the ratio of medians, as text and, with
// --json FILE, as JSON.
//
//   build/bench/bench_serve --config configs/panda_ball.yaml --n 1000 --k 20 --seed 1
//
// --cli defaults to ../bin/throwkit next to this program (the build tree's layout).
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "throwkit_apps/experiment_range.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

struct Stats {
  double median = 0, p99 = 0, mean = 0, min = 0, max = 0;
  std::size_t n = 0;
};

Stats stats(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.n = v.size();
  // nearest-rank percentiles
  auto rank = [&](double p) { return v[std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(p * v.size())) - 1)]; };
  s.median = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  s.p99 = rank(0.99);
  for (double x : v) s.mean += x / v.size();
  s.min = v.front();
  s.max = v.back();
  return s;
}

nlohmann::json to_json(const Stats& s) {
  return {{"n", s.n}, {"median_ms", s.median}, {"p99_ms", s.p99}, {"mean_ms", s.mean}, {"min_ms", s.min}, {"max_ms", s.max}};
}

/// A child process with its stdin and stdout on pipes (stderr inherited).
struct Child {
  pid_t pid = -1;
  FILE* to = nullptr;    // the child's stdin
  FILE* from = nullptr;  // the child's stdout
};

Child spawn(const std::vector<std::string>& args) {
  int in[2], out[2];
  if (pipe(in) != 0 || pipe(out) != 0) throw std::runtime_error("pipe failed");
  Child c;
  c.pid = fork();
  if (c.pid < 0) throw std::runtime_error("fork failed");
  if (c.pid == 0) {
    dup2(in[0], 0);
    dup2(out[1], 1);
    close(in[0]), close(in[1]), close(out[0]), close(out[1]);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    std::perror("exec");
    _exit(127);
  }
  close(in[0]);
  close(out[1]);
  c.to = fdopen(in[1], "w");
  c.from = fdopen(out[0], "r");
  return c;
}

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Reads one line (any length) from f; false at end of file.
bool read_line(FILE* f, std::string& line) {
  line.clear();
  char buf[65536];
  while (std::fgets(buf, sizeof buf, f)) {
    line += buf;
    if (!line.empty() && line.back() == '\n') return true;
  }
  return !line.empty();
}

std::string self_dir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  std::string p(buf, static_cast<std::size_t>(n));
  return p.substr(0, p.rfind('/'));
}

struct Args {
  std::string cli = self_dir() + "/../bin/throwkit", config = "configs/panda_ball.yaml", json_out;
  int n = 1000, k = 20;
  unsigned seed = 1;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) throw std::runtime_error("missing value after " + k);
    const std::string v = argv[++i];
    if (k == "--cli") a.cli = v;
    else if (k == "--config") a.config = v;
    else if (k == "--n") a.n = std::stoi(v);
    else if (k == "--k") a.k = std::stoi(v);
    else if (k == "--seed") a.seed = static_cast<unsigned>(std::stoul(v));
    else if (k == "--json") a.json_out = v;
    else throw std::runtime_error("unknown option " + k + " (--cli, --config, --n, --k, --seed, --json)");
  }
  if (a.n < 1 || a.k < 1) throw std::runtime_error("--n and --k must be >= 1");
  return a;
}

std::string target_text(const Eigen::Vector3d& t) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g", t.x(), t.y(), t.z());
  return buf;
}

/// Round trips of n plan requests (samples: with or without the sampled arrays) to one server.
struct ServeRun {
  std::vector<double> full, lean, server_side;
  double startup_ms = 0;
  int feasible = 0;
};

ServeRun bench_server(const Args& a, const std::vector<Eigen::Vector3d>& targets) {
  ServeRun r;
  const auto t0 = Clock::now();
  Child c = spawn({a.cli, "serve", "--config", a.config});
  std::string line;
  std::fputs("{\"op\": \"info\", \"id\": \"start\"}\n", c.to);
  std::fflush(c.to);
  if (!read_line(c.from, line)) throw std::runtime_error("the server gave no response");
  r.startup_ms = ms_since(t0);
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t i = 0; i < targets.size(); ++i) {
      nlohmann::json req = {{"op", "plan"}, {"id", static_cast<int>(i)}, {"target", {targets[i].x(), targets[i].y(), targets[i].z()}}};
      if (pass == 1) req["samples"] = false;
      const std::string text = req.dump() + "\n";
      const auto t = Clock::now();
      std::fputs(text.c_str(), c.to);
      std::fflush(c.to);
      if (!read_line(c.from, line)) throw std::runtime_error("the server stopped answering");
      (pass == 0 ? r.full : r.lean).push_back(ms_since(t));
      const nlohmann::json resp = nlohmann::json::parse(line);
      if (resp.at("id") != static_cast<int>(i) || !resp.at("ok").get<bool>())
        throw std::runtime_error("unexpected response: " + line.substr(0, 300));
      if (pass == 0) {
        r.feasible += resp.at("feasible").get<bool>();
        r.server_side.push_back(resp.at("latency_ms").get<double>());
      }
    }
  }
  std::fputs("{\"op\": \"shutdown\", \"id\": \"end\"}\n", c.to);
  std::fflush(c.to);
  read_line(c.from, line);
  std::fclose(c.to);
  std::fclose(c.from);
  if (wait_exit(c.pid) != 0) throw std::runtime_error("the server did not exit with 0");
  return r;
}

std::vector<double> bench_cli(const Args& a, const std::vector<Eigen::Vector3d>& targets) {
  std::vector<double> ms;
  for (int i = 0; i < a.k; ++i) {
    const auto t = Clock::now();
    Child c = spawn({a.cli, "plan", "--config", a.config, "--json", "--target=" + target_text(targets[static_cast<std::size_t>(i) % targets.size()])});
    std::fclose(c.to);
    std::string line, all;
    while (read_line(c.from, line)) all += line;
    std::fclose(c.from);
    const int code = wait_exit(c.pid);
    ms.push_back(ms_since(t));
    if (code != 0 && code != 2) throw std::runtime_error("throwkit plan exited with " + std::to_string(code));
  }
  return ms;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Args a = parse(argc, argv);
    throwkit::experiments::TargetStream stream(a.seed);
    std::vector<Eigen::Vector3d> targets;
    for (int i = 0; i < a.n; ++i) targets.push_back(stream.next_position());
    std::cerr << "bench_serve: " << a.n << " requests to one `throwkit serve`, then " << a.k << " `throwkit plan` processes\n";
    const ServeRun s = bench_server(a, targets);
    const std::vector<double> cli = bench_cli(a, targets);
    const Stats full = stats(s.full), lean = stats(s.lean), side = stats(s.server_side), proc = stats(cli);
    std::printf("config %s, seed %u, %d targets (%d feasible)\n", a.config.c_str(), a.seed, a.n, s.feasible);
    std::printf("server start (spawn to first response): %.1f ms\n", s.startup_ms);
    std::printf("%-44s %8s %10s %10s\n", "", "n", "median ms", "p99 ms");
    std::printf("%-44s %8zu %10.3f %10.3f\n", "serve round trip, full plan JSON", full.n, full.median, full.p99);
    std::printf("%-44s %8zu %10.3f %10.3f\n", "serve round trip, \"samples\": false", lean.n, lean.median, lean.p99);
    std::printf("%-44s %8zu %10.3f %10.3f\n", "  of which server-side (latency_ms, full)", side.n, side.median, side.p99);
    std::printf("%-44s %8zu %10.3f %10.3f\n", "throwkit plan --json, one process each", proc.n, proc.median, proc.p99);
    std::printf("ratio of medians, CLI / serve (full): %.0f x\n", proc.median / full.median);
    if (!a.json_out.empty()) {
      nlohmann::json j = {{"config", a.config}, {"seed", a.seed}, {"targets", a.n}, {"feasible", s.feasible},
                          {"server_startup_ms", s.startup_ms}, {"serve_full", to_json(full)},
                          {"serve_lean", to_json(lean)}, {"serve_server_side", to_json(side)},
                          {"cli_per_process", to_json(proc)}, {"ratio_median_cli_over_serve", proc.median / full.median}};
      std::ofstream(a.json_out + ".tmp") << j.dump(1) << "\n";
      std::rename((a.json_out + ".tmp").c_str(), a.json_out.c_str());
    }
  } catch (const std::exception& e) {
    std::cerr << "bench_serve: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
