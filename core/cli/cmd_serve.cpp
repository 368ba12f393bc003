// `throwkit serve`: keeps a config's setup loaded and answers newline-delimited JSON requests on
// stdin with one JSON line each on stdout (throwkit::Service; protocol in docs/server.md), or, with
// --socket PATH, on a Unix-domain stream socket (one client at a time, each until it closes).
// Progress and diagnostics go to stderr only. Exit 0 at end of input or after a shutdown request,
// 1 when the config cannot be loaded or the socket cannot be created.
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>

#include "command.hpp"
#include "throwkit/config.hpp"
#include "throwkit/planner.hpp"
#include "throwkit/service.hpp"
#include "throwkit/setup.hpp"
#include "throwkit_apps/sim_trials.hpp"

namespace throwkit::cli {
namespace {

struct ServeArgs {
  std::string config = "configs/panda_ball.yaml", socket;
  int max_plans = 64;
  std::size_t max_line_bytes = 1 << 20;
};

/// Blank lines are not requests (they get no response).
bool blank(const std::string& s) { return s.find_first_not_of(" \t\r") == std::string::npos; }

/// Lines from a socket, each kept to at most max + 1 bytes (the rest discarded), as
/// read_line_bounded does for a stream.
class SocketLines {
 public:
  SocketLines(int fd, std::size_t max) : fd_(fd), max_(max) {}
  bool next(std::string& line) {
    line.clear();
    bool any = false;
    for (;;) {
      if (pos_ == len_) {
        const ssize_t n = ::read(fd_, buf_, sizeof buf_);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return any;
        pos_ = 0;
        len_ = static_cast<std::size_t>(n);
      }
      any = true;
      const char c = buf_[pos_++];
      if (c == '\n') break;
      if (line.size() <= max_) line.push_back(c);
    }
    if (!line.empty() && line.back() == '\r' && line.size() <= max_) line.pop_back();
    return true;
  }

 private:
  int fd_;
  std::size_t max_, pos_ = 0, len_ = 0;
  char buf_[65536];
};

bool send_all(int fd, const std::string& text) {
  for (std::size_t done = 0; done < text.size();) {
    const ssize_t n = ::send(fd, text.data() + done, text.size() - done, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

/// A listening Unix-domain socket at `path`; refuses an existing path (never removes a file).
int listen_unix(const std::string& path) {
  sockaddr_un addr{};
  if (path.size() >= sizeof addr.sun_path)
    throw Error("--socket: path longer than " + std::to_string(sizeof addr.sun_path - 1) + " characters: " + path);
  struct stat st{};
  if (::stat(path.c_str(), &st) == 0)
    throw Error("--socket: " + path + " exists (a server running, or a stale socket); remove it or choose another path");
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  if (fd < 0) throw Error(std::string("--socket: socket() failed: ") + std::strerror(errno));
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || ::listen(fd, 4) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    throw Error("--socket: cannot listen on " + path + ": " + why);
  }
  return fd;
}

/// Serves clients one after the other until a shutdown request; removes the socket file at the end.
void serve_socket(Service& service, const std::string& path, std::size_t max_line_bytes) {
  const int lfd = listen_unix(path);
  std::cerr << "throwkit serve: listening on " << path << std::endl;
  std::string line;
  while (!service.shutdown_requested()) {
    const int cfd = ::accept(lfd, nullptr, nullptr);
    if (cfd < 0) {
      if (errno == EINTR) continue;
      std::cerr << "throwkit serve: accept failed: " << std::strerror(errno) << "\n";
      break;
    }
    SocketLines lines(cfd, max_line_bytes);
    while (!service.shutdown_requested() && lines.next(line)) {
      if (blank(line)) continue;
      if (!send_all(cfd, response_line(service.handle_line(line)) + "\n")) break;  // the client went away
    }
    ::close(cfd);
  }
  ::close(lfd);
  ::unlink(path.c_str());
}

CommandRegistration reg_serve(41, [](CLI::App& app) {
  auto a = std::make_shared<ServeArgs>();
  auto* cmd = app.add_subcommand(
      "serve", "Keep the setup loaded and answer JSON requests, one per line on stdin, one JSON line each on stdout "
               "(ops: plan, replan, simulate, info, shutdown; see docs/server.md)");
  cmd->add_option("--config", a->config, "Config YAML")->capture_default_str();
  cmd->add_option("--socket", a->socket,
                  "Listen on this Unix-domain socket path instead of stdin/stdout (one client at a time; the path "
                  "must not exist; removed at shutdown)");
  cmd->add_option("--max-plans", a->max_plans, "Plans remembered for replan/simulate (the oldest is dropped)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--max-line-bytes", a->max_line_bytes, "Longest request line accepted (bytes)")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{64}, std::size_t{1} << 30));
  cmd->callback([a] {
    std::ios::sync_with_stdio(false);
    struct stat st{};
    if (!a->socket.empty() && ::stat(a->socket.c_str(), &st) == 0)  // before the long load; checked again at bind
      throw Error("--socket: " + a->socket + " exists (a server running, or a stale socket); remove it or choose another path");
    Config cfg = load_config(a->config);
    std::cerr << "throwkit serve: loading " << cfg.file << "\n";
    auto setup = make_setup(cfg, SetupOptions{.progress = true});
    ServiceOptions so;
    so.max_plans = a->max_plans;
    so.max_line_bytes = a->max_line_bytes;
    try {
      so.simulator = experiments::simulator_for(*setup);
    } catch (const std::exception& e) {
      so.no_simulator_reason = e.what();
    }
    Service service(setup, load_planner_options(cfg), so);
    std::cerr << "throwkit serve: ready (" << setup->robot.name << ", " << setup->robot.total_dof()
              << " DoFs); one JSON request per line on " << (a->socket.empty() ? "stdin" : a->socket)
              << ", e.g. {\"op\": \"plan\", \"id\": 1, \"target\": [0.9, 0.3, -0.2]}"
              << std::endl;
    if (!a->socket.empty()) {
      serve_socket(service, a->socket, so.max_line_bytes);
      std::cerr << "throwkit serve: shutdown\n";
      return;
    }
    std::string line;
    while (read_line_bounded(std::cin, line, so.max_line_bytes)) {
      if (blank(line)) continue;
      std::cout << response_line(service.handle_line(line)) << '\n' << std::flush;
      if (service.shutdown_requested()) break;
    }
    std::cerr << "throwkit serve: " << (service.shutdown_requested() ? "shutdown" : "end of input") << "\n";
  });
});

}  // namespace
}  // namespace throwkit::cli
