// `throwkit serve` and `throwkit plan --targets` as a user runs them, on configs/panda_ball.yaml:
// - serve: 1000 plan requests (seeded draw over D4.5's experiment range) with one malformed line
//   in the middle, then shutdown and a request after it: one JSON line per request with the
//   request's id, an error object for the malformed line, the next request answered, nothing after
//   shutdown, exit 0, stdout holding only responses (progress on stderr); served plans equal
//   `throwkit plan --json` for the same targets (status, release time, candidates); a sample of
//   responses validates against schema/serve.schema.json (tests/server/validate_serve.py).
// - plan --targets: one plan JSON line per target in file order, agreeing with single plans; exit 2
//   with an infeasible target; --out writes an array; a malformed file names its line.
#include <gtest/gtest.h>

#include "cli_util.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using nlohmann::json;
using throwkit::test::run;
using throwkit::test::slurp;
namespace fs = std::filesystem;

namespace {
const std::string kSrc = THROWKIT_SOURCE_DIR;
const std::string kCli = THROWKIT_CLI;
const std::string kConfig = kSrc + "/configs/panda_ball.yaml";

fs::path work_dir(const std::string& name) {
  fs::path d = fs::path(THROWKIT_BINARY_DIR) / "test_serve_cli" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Runs `args` with stdin from `in`, stdout to `out`, stderr to `err`; returns the exit status.
int run_redirected(const std::string& args, const fs::path& in, const fs::path& out, const fs::path& err) {
  const std::string cmd = kCli + " " + args + " < '" + in.string() + "' > '" + out.string() + "' 2> '" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::vector<std::string> lines_of(const fs::path& p) {
  std::vector<std::string> out;
  std::ifstream f(p);
  for (std::string l; std::getline(f, l);) out.push_back(l);
  return out;
}

// D4.5's experiment range: 0.6-1.3 m from the arm base, 0.05-0.3 m below it, any azimuth.
std::vector<std::array<double, 3>> draw_targets(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(0.6, 1.3), az(-M_PI, M_PI), z(-0.3, -0.05);
  std::vector<std::array<double, 3>> out;
  for (int i = 0; i < n; ++i) {
    const double r = d(rng), a = az(rng);
    out.push_back({r * std::cos(a), r * std::sin(a), z(rng)});
  }
  return out;
}

std::string target_arg(const std::array<double, 3>& t) {
  std::ostringstream s;
  s.precision(17);
  s << t[0] << "," << t[1] << "," << t[2];
  return s.str();
}

// The program's stdout only (stderr to `err`).
std::string run_stdout(const std::string& args, int& code, const std::string& err = "/dev/null") {
  return run("{ " + kCli + " " + args + " 2>'" + err + "'; }", code);
}

json plan_cli(const std::array<double, 3>& t) {
  int code = 0;
  std::string out = run_stdout("plan --config " + kConfig + " --json --target=" + target_arg(t), code);
  EXPECT_TRUE(code == 0 || code == 2) << out;
  return json::parse(out);
}

TEST(ServeCli, AThousandRequestsAMalformedLineAndShutdown) {
  const fs::path dir = work_dir("thousand");
  const auto targets = draw_targets(1000, 20261220);
  const int bad_at = 500;   // the malformed line comes before request bad_at
  const int full_every = 100;  // every 100th request asks for the trajectory (schema sample)
  {
    std::ofstream in(dir / "requests.jsonl");
    for (int i = 0; i < 1000; ++i) {
      if (i == bad_at) in << "{\"op\": \"plan\", \"id\": \"broken\", \"target\": [0.9, 0.3\n";
      json req = {{"op", "plan"}, {"id", i}, {"target", targets[static_cast<std::size_t>(i)]}};
      if (i % full_every != 0) req["samples"] = false;
      in << req.dump() << "\n";
      if (i == 10) in << "\n";  // a blank line is not a request
    }
    in << R"({"op": "info", "id": "info"})" << "\n";
    in << R"({"op": "shutdown", "id": "bye"})" << "\n";
    in << R"({"op": "info", "id": "after shutdown"})" << "\n";
  }
  const int code = run_redirected("serve --config " + kConfig, dir / "requests.jsonl", dir / "responses.jsonl",
                                  dir / "stderr.txt");
  ASSERT_EQ(code, 0) << slurp(dir / "stderr.txt");
  const auto lines = lines_of(dir / "responses.jsonl");
  ASSERT_EQ(lines.size(), 1000u + 1 + 2) << "one response per request, none after shutdown";
  std::vector<json> r;
  for (const std::string& l : lines) {
    json j = json::parse(l, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << "stdout holds a non-JSON line: " << l.substr(0, 200);
    r.push_back(std::move(j));
  }
  int feasible = 0;
  for (int i = 0, k = 0; i < 1000; ++i, ++k) {
    if (i == bad_at) {
      EXPECT_FALSE(r[k].at("ok").get<bool>());
      EXPECT_EQ(r[k].at("error").at("code"), "parse_error");
      EXPECT_TRUE(r[k].at("id").is_null());
      ++k;
    }
    ASSERT_TRUE(r[k].at("ok").get<bool>()) << r[k].dump().substr(0, 400);
    EXPECT_EQ(r[k].at("id").get<int>(), i);
    EXPECT_EQ(r[k].at("plan").contains("trajectory"), i % full_every == 0 && r[k].at("feasible").get<bool>());
    feasible += r[k].at("feasible").get<bool>();
  }
  EXPECT_GT(feasible, 500);  // most of the experiment range is reachable (README: ~87%)
  EXPECT_EQ(r[1001].at("id"), "info");
  EXPECT_EQ(r[1001].at("info").at("joint_names").size(), 7u);
  EXPECT_EQ(r[1002].at("id"), "bye");
  EXPECT_EQ(r[1002].at("op"), "shutdown");
  std::cout << "serve: " << feasible << "/1000 feasible\n";

  // The same targets through the per-process CLI: same status, release time, candidates.
  for (int i : {0, 1, 2, 3, bad_at, 999}) {
    const json& served = r[static_cast<std::size_t>(i + (i >= bad_at ? 1 : 0))].at("plan");
    const json single = plan_cli(targets[static_cast<std::size_t>(i)]);
    EXPECT_EQ(served.at("status"), single.at("status")) << "target " << i;
    EXPECT_EQ(served.at("candidates"), single.at("candidates")) << "target " << i;
    if (single.at("feasible").get<bool>()) {
      EXPECT_NEAR(served.at("release").at("time").get<double>(), single.at("release").at("time").get<double>(), 1e-12);
    }
  }

  // A sample of the real responses (errors, infos, plans with and without trajectory) against the
  // schema; then a broken response, which the validator must refuse.
  {
    std::ofstream sample(dir / "sample.jsonl");
    for (std::size_t k = 0; k < lines.size(); k += 37) sample << lines[k] << "\n";
    sample << lines[bad_at] << "\n" << lines[1001] << "\n" << lines[1002] << "\n" << lines[0] << "\n";
  }
  int vcode = 0;
  const std::string validator = "/usr/bin/python3 " + kSrc + "/tests/server/validate_serve.py " + kSrc + "/schema ";
  std::string vout = run(validator + (dir / "sample.jsonl").string(), vcode);
  EXPECT_EQ(vcode, 0) << vout;
  {
    json broken = r[1];
    broken.erase("id");
    std::ofstream(dir / "broken.jsonl") << broken.dump() << "\n";
  }
  vout = run(validator + (dir / "broken.jsonl").string(), vcode);
  EXPECT_EQ(vcode, 1) << "the validator accepted a response without an id: " << vout;
}

TEST(ServeCli, EndOfInputEndsTheServerAndStdoutHasOnlyResponses) {
  const fs::path dir = work_dir("eof");
  std::ofstream(dir / "in.jsonl") << R"({"op": "plan", "id": "x", "target": [0.9, 0.3, -0.2], "samples": false})"
                                  << "\n" << R"({"op": "simulate", "id": "s", "plan": "x"})";  // no final newline
  ASSERT_EQ(run_redirected("serve --config " + kConfig, dir / "in.jsonl", dir / "out.jsonl", dir / "err.txt"), 0)
      << slurp(dir / "err.txt");
  const auto lines = lines_of(dir / "out.jsonl");
  ASSERT_EQ(lines.size(), 2u) << slurp(dir / "out.jsonl");
  EXPECT_EQ(json::parse(lines[0]).at("id"), "x");
  const json sim = json::parse(lines[1]);
  EXPECT_EQ(sim.at("id"), "s");
  // panda_ball names no simulator: the first simulator plugin is used when one is built, else an error
  if (!sim.at("ok").get<bool>()) {
    EXPECT_EQ(sim.at("error").at("code"), "no_simulator") << lines[1];
  } else {
    EXPECT_TRUE(sim.at("outcome").at("in_box").get<bool>()) << lines[1];  // the nominal, verified throw
  }
  EXPECT_NE(slurp(dir / "err.txt").find("ready"), std::string::npos);
  // a config that does not load: exit 1, nothing on stdout
  std::ofstream(dir / "empty.jsonl") << "";
  EXPECT_EQ(run_redirected("serve --config /nonexistent.yaml", dir / "empty.jsonl", dir / "out2.jsonl", dir / "err2.txt"), 1);
  EXPECT_TRUE(slurp(dir / "out2.jsonl").empty());
}

// One client connection to a Unix-domain socket: sends lines, reads one response line per request.
class SocketClient {
 public:
  explicit SocketClient(const std::string& path) {
    fd_ = ::socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", path.c_str());
    ok_ = fd_ >= 0 && ::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  }
  ~SocketClient() {
    if (fd_ >= 0) ::close(fd_);
  }
  bool ok() const { return ok_; }
  json ask(const std::string& line) {
    const std::string text = line + "\n";
    if (::send(fd_, text.data(), text.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(text.size())) return nullptr;
    std::string reply;
    char c;
    while (::read(fd_, &c, 1) == 1 && c != '\n') reply.push_back(c);
    return json::parse(reply, nullptr, false);
  }

 private:
  int fd_ = -1;
  bool ok_ = false;
};

TEST(ServeCli, UnixSocketServesClientsOneAfterTheOther) {
  const fs::path dir = work_dir("socket");
  const fs::path sock = dir / "throwkit.sock";
  const std::string cmd = "(" + kCli + " serve --config " + kConfig + " --socket '" + sock.string() + "' < /dev/null > '" +
                          (dir / "out.txt").string() + "' 2> '" + (dir / "err.txt").string() + "'; echo $? > '" +
                          (dir / "rc.txt").string() + "') &";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  for (int i = 0; i < 1200 && !fs::exists(sock) && !fs::exists(dir / "rc.txt"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_TRUE(fs::exists(sock)) << slurp(dir / "err.txt");
  {
    SocketClient c(sock.string());
    ASSERT_TRUE(c.ok());
    json r = c.ask(R"({"op": "plan", "id": 1, "target": [0.9, 0.3, -0.2], "samples": false})");
    ASSERT_TRUE(r.is_object());
    EXPECT_EQ(r.at("id"), 1);
    EXPECT_TRUE(r.at("feasible").get<bool>()) << r.dump();
    EXPECT_EQ(c.ask("{broken").at("error").at("code"), "parse_error");
    EXPECT_EQ(c.ask(R"({"op": "info", "id": 2})").at("id"), 2);
  }
  {
    // a second client, after the first closed: the remembered plan is still there
    SocketClient c(sock.string());
    ASSERT_TRUE(c.ok());
    json r = c.ask(R"({"op": "replan", "id": 3, "from": {"plan": 1, "t": 0.1}, "samples": false})");
    EXPECT_TRUE(r.at("ok").get<bool>()) << r.dump();
    EXPECT_EQ(c.ask(R"({"op": "shutdown", "id": 4})").at("op"), "shutdown");
  }
  for (int i = 0; i < 300 && !fs::exists(dir / "rc.txt"); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(slurp(dir / "rc.txt"), "0\n");
  EXPECT_FALSE(fs::exists(sock)) << "the socket file is removed at shutdown";
  EXPECT_TRUE(slurp(dir / "out.txt").empty());
  // an existing path is refused, not removed
  std::ofstream(dir / "taken") << "x";
  int code = 0;
  std::string msg = run(kCli + " serve --config " + kConfig + " --socket " + (dir / "taken").string() + " < /dev/null", code);
  EXPECT_EQ(code, 1);
  EXPECT_NE(msg.find("exists"), std::string::npos) << msg;
  EXPECT_TRUE(fs::exists(dir / "taken"));
}

TEST(PlanTargetsCli, BatchAgreesWithSinglePlans) {
  const fs::path dir = work_dir("batch");
  const auto targets = draw_targets(4, 5);
  {
    std::ofstream f(dir / "targets.txt");
    f << "# x, y, z (m)\n\n";
    for (const auto& t : targets) f << target_arg(t) << "   # drawn\n";
    f << "6.0 0.0 -0.2\n";  // out of reach: infeasible
  }
  int code = 0;
  std::string out = run_stdout("plan --config " + kConfig + " --targets " + (dir / "targets.txt").string(), code,
                               (dir / "err.txt").string());
  EXPECT_EQ(code, 2) << out << slurp(dir / "err.txt");  // one target is infeasible
  std::istringstream s(out);
  std::vector<json> plans;
  for (std::string l; std::getline(s, l);) plans.push_back(json::parse(l));
  ASSERT_EQ(plans.size(), 5u) << out;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const json single = plan_cli(targets[i]);
    EXPECT_EQ(plans[i].at("status"), single.at("status"));
    EXPECT_EQ(plans[i].at("target"), single.at("target"));
    if (single.at("feasible").get<bool>()) {
      EXPECT_NEAR(plans[i].at("release").at("time").get<double>(), single.at("release").at("time").get<double>(), 1e-12);
    }
  }
  EXPECT_FALSE(plans[4].at("feasible").get<bool>());
  const std::string err = slurp(dir / "err.txt");
  EXPECT_NE(err.find("5 targets from"), std::string::npos) << err;

  // --out: a JSON array, stdout empty
  out = run_stdout("plan --config " + kConfig + " --targets " + (dir / "targets.txt").string() + " --out " +
                       (dir / "all.json").string(),
                   code);
  EXPECT_EQ(code, 2);
  EXPECT_TRUE(out.empty()) << out;
  const json all = json::parse(slurp(dir / "all.json"));
  ASSERT_TRUE(all.is_array());
  ASSERT_EQ(all.size(), 5u);
  EXPECT_EQ(all[0].at("status"), plans[0].at("status"));

  // all feasible: exit 0
  std::ofstream(dir / "ok.txt") << "0.9,0.3,-0.2\n";
  run(kCli + " plan --config " + kConfig + " --targets " + (dir / "ok.txt").string(), code);
  EXPECT_EQ(code, 0);

  // malformed: the file and line are named, exit 1
  std::ofstream(dir / "bad.txt") << "0.9,0.3,-0.2\n# ok\n0.9,0.3\n";
  std::string msg = run(kCli + " plan --config " + kConfig + " --targets " + (dir / "bad.txt").string(), code);
  EXPECT_EQ(code, 1);
  EXPECT_NE(msg.find("bad.txt:3: expected 3 numbers"), std::string::npos) << msg;
  std::ofstream(dir / "nan.txt") << "0.9,nan,-0.2\n";
  msg = run(kCli + " plan --config " + kConfig + " --targets " + (dir / "nan.txt").string(), code);
  EXPECT_EQ(code, 1);
  EXPECT_NE(msg.find("nan.txt:1: 'nan' is not a finite number"), std::string::npos) << msg;
}

TEST(PlanCli, HumanReadableNumbersAreRounded) {
  int code = 0;
  const std::string out = run_stdout("plan --config " + kConfig + " --target 0.9,0.3,-0.2", code);
  ASSERT_EQ(code, 0) << out;
  EXPECT_EQ(out.find("e-"), std::string::npos) << out;  // no exponent notation
  // every number printed has at most 3 decimals
  std::istringstream s(out);
  for (std::string tok; s >> tok;) {
    const auto dot = tok.find('.');
    if (dot == std::string::npos) continue;
    std::size_t digits = 0;
    while (dot + 1 + digits < tok.size() && std::isdigit(static_cast<unsigned char>(tok[dot + 1 + digits]))) ++digits;
    EXPECT_LE(digits, 3u) << tok << " in\n" << out;
  }
}

}  // namespace
