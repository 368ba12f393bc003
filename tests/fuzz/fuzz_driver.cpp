// The seeded-mutation driver of fuzz_driver.hpp.
#include "fuzz_driver.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>
#include <typeinfo>

#include "throwkit/error.hpp"

namespace throwkit::fuzz {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double env_double(const char* name, double fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  char* end = nullptr;
  const double d = std::strtod(v, &end);
  if (end == v || *end || !(d > 0)) {
    std::cerr << "fuzz: ignoring " << name << "='" << v << "' (expected a positive number)\n";
    return fallback;
  }
  return d;
}

// What the signal handler and the watchdog print: prepared before each input, read without
// allocation.
char g_current[1024] = "fuzz: no input running\n";
std::atomic<long> g_started_ms{-1};  // start of the current input (ms since epoch of Clock), -1: idle

void on_signal(int sig) {
  const char head[] = "\nfuzz: signal while running an input: ";
  ssize_t ignored = ::write(2, head, sizeof head - 1);
  ignored = ::write(2, g_current, std::strlen(g_current));
  (void)ignored;
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

void install_signal_handlers() {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  // the sanitizer's own SEGV handler reports better; its abort (abort_on_error=1) reaches ours
  const int sigs[] = {SIGABRT};
#else
  const int sigs[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};
#endif
  for (int s : sigs) std::signal(s, on_signal);
}

long now_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now().time_since_epoch()).count();
}

long rss_mb() {
  std::ifstream in("/proc/self/statm");
  long size = 0, resident = 0;
  in >> size >> resident;
  return resident * (::sysconf(_SC_PAGESIZE) / 1024) / 1024;
}

// Aborts the process (naming the input) when an input runs for 3x the per-input bound (a hang)
// or the resident size passes the bound (unbounded memory).
class Watchdog {
 public:
  Watchdog(double input_seconds, long rss_limit_mb)
      : hang_ms_(static_cast<long>(3000 * input_seconds)), rss_limit_(rss_limit_mb), th_([this] { loop(); }) {}
  ~Watchdog() {
    stop_ = true;
    th_.join();
  }

 private:
  void loop() {
    while (!stop_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      const long t0 = g_started_ms.load();
      const long rss = rss_mb();
      const bool hang = t0 >= 0 && now_ms() - t0 > hang_ms_;
      if (hang || rss > rss_limit_) {
        std::fprintf(stderr, "\nfuzz: %s (%ld MB resident, bound %ld MB; %ld ms, bound %ld ms) on %s",
                     hang ? "HANG" : "MEMORY BOUND EXCEEDED", rss, rss_limit_, t0 >= 0 ? now_ms() - t0 : 0L,
                     hang_ms_, g_current);
        std::fflush(stderr);
        std::_Exit(86);
      }
    }
  }
  long hang_ms_, rss_limit_;
  std::atomic<bool> stop_{false};
  std::thread th_;
};

void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream o(path, std::ios::binary | std::ios::trunc);
  o.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!o) throw std::runtime_error("fuzz: cannot write " + path);
}

std::size_t pick(std::mt19937_64& rng, std::size_t n) {
  return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
}

std::vector<std::pair<std::size_t, std::size_t>> line_spans(const std::string& s) {
  std::vector<std::pair<std::size_t, std::size_t>> out;  // [begin, end) including '\n'
  std::size_t b = 0;
  while (b < s.size()) {
    std::size_t e = s.find('\n', b);
    e = e == std::string::npos ? s.size() : e + 1;
    out.emplace_back(b, e);
    b = e;
  }
  return out;
}

// One mutation of s in place.
void mutate_once(std::string& s, const std::string& other, const FuzzSpec& spec, std::mt19937_64& rng) {
  const auto& dict = spec.dictionary.empty() ? number_tokens() : spec.dictionary;
  switch (pick(rng, spec.text ? 11 : 7)) {
    case 0:  // flip a bit
      if (!s.empty()) s[pick(rng, s.size())] ^= static_cast<char>(1 << pick(rng, 8));
      break;
    case 1:  // random byte
      if (!s.empty()) s[pick(rng, s.size())] = static_cast<char>(pick(rng, 256));
      break;
    case 2:  // truncate
      s.resize(pick(rng, s.size() + 1));
      break;
    case 3: {  // erase a range
      if (s.empty()) break;
      const std::size_t a = pick(rng, s.size());
      s.erase(a, 1 + pick(rng, std::min<std::size_t>(64, s.size() - a)));
      break;
    }
    case 4: {  // duplicate a slice
      if (s.empty()) break;
      const std::size_t a = pick(rng, s.size()), len = 1 + pick(rng, std::min<std::size_t>(256, s.size() - a));
      s.insert(pick(rng, s.size() + 1), s.substr(a, len));
      break;
    }
    case 5:  // insert a dictionary token
      s.insert(pick(rng, s.size() + 1), dict[pick(rng, dict.size())]);
      break;
    case 6: {  // splice: a prefix of s and a suffix of another corpus input
      const std::size_t a = pick(rng, s.size() + 1), b = pick(rng, other.size() + 1);
      s = s.substr(0, a) + other.substr(b);
      break;
    }
    case 7: {  // replace a number by a dictionary token (huge, NaN, negative...)
      std::size_t at = s.find_first_of("0123456789", pick(rng, s.size() + 1));
      if (at == std::string::npos) at = s.find_first_of("0123456789");
      if (at == std::string::npos) break;
      std::size_t b = at, e = at;
      while (b > 0 && std::strchr("0123456789.eE+-", s[b - 1])) --b;
      while (e < s.size() && std::strchr("0123456789.eE+-", s[e])) ++e;
      s.replace(b, e - b, dict[pick(rng, dict.size())]);
      break;
    }
    case 8: {  // duplicate a line (duplicate keys, repeated elements)
      auto lines = line_spans(s);
      if (lines.empty()) break;
      const auto [b, e] = lines[pick(rng, lines.size())];
      const auto [b2, e2] = lines[pick(rng, lines.size())];
      std::string line = s.substr(b, e - b);
      if (line.empty() || line.back() != '\n') line += '\n';
      s.insert(b2, line);
      (void)e2;
      break;
    }
    case 9: {  // delete a line
      auto lines = line_spans(s);
      if (lines.empty()) break;
      const auto [b, e] = lines[pick(rng, lines.size())];
      s.erase(b, e - b);
      break;
    }
    default: {  // repeat a token many times (deep nesting, long scalars)
      const std::string& t = dict[pick(rng, dict.size())];
      const std::size_t n = 1 + pick(rng, 5000);
      std::string rep;
      rep.reserve(n * t.size());
      for (std::size_t i = 0; i < n; ++i) rep += t;
      s.insert(pick(rng, s.size() + 1), rep);
      break;
    }
  }
}

}  // namespace

const std::vector<std::string>& number_tokens() {
  static const std::vector<std::string> t = {
      "1e300", "-1e300", "1e-300", "1e308", "1e309", "-1e400", "nan", ".nan", "NaN", "inf", "-inf", ".inf",
      "-.inf", "0", "-0", "-1", "1e-12", "1e9", "2147483648", "-2147483649", "18446744073709551616",
      "0x10", "1e", ".", "-", "1.5.3", "123456789012345678901234567890"};
  return t;
}

FuzzBudget FuzzBudget::from_env() {
  FuzzBudget b;
  b.seconds = env_double("THROWKIT_FUZZ_SECONDS", b.seconds);
  b.iterations = static_cast<long>(env_double("THROWKIT_FUZZ_ITERATIONS", static_cast<double>(b.iterations)));
  b.seed = static_cast<std::uint64_t>(env_double("THROWKIT_FUZZ_SEED", static_cast<double>(b.seed)));
  b.input_seconds = env_double("THROWKIT_FUZZ_INPUT_SECONDS", b.input_seconds);
  b.rss_mb = static_cast<long>(env_double("THROWKIT_FUZZ_RSS_MB", static_cast<double>(b.rss_mb)));
  return b;
}

std::string work_dir() {
  const fs::path d = fs::path(THROWKIT_BINARY_DIR) / "fuzz_work" / std::to_string(::getpid());
  fs::create_directories(d);
  return d.string();
}

std::vector<std::pair<std::string, std::string>> load_corpus(const std::string& name) {
  const fs::path dir = fs::path(THROWKIT_FUZZ_CORPUS_DIR) / name;
  std::vector<std::pair<std::string, std::string>> out;
  if (!fs::is_directory(dir)) throw std::runtime_error("fuzz: no corpus folder " + dir.string());
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    out.emplace_back(e.path().filename().string(), ss.str());
  }
  std::sort(out.begin(), out.end());
  if (out.empty()) throw std::runtime_error("fuzz: empty corpus folder " + dir.string());
  return out;
}

std::string mutate(const std::string& s, const std::string& other, const FuzzSpec& spec, std::mt19937_64& rng) {
  std::string out = s;
  const std::size_t rounds = 1 + pick(rng, 4);
  for (std::size_t k = 0; k < rounds; ++k) mutate_once(out, other, spec, rng);
  if (spec.fixup && std::uniform_real_distribution<double>(0, 1)(rng) < spec.fixup_probability) spec.fixup(out, rng);
  return out;
}

FuzzResult run_fuzz(const FuzzSpec& spec, const FuzzBudget& budget) {
  FuzzResult res;
  const auto corpus = load_corpus(spec.name);
  const std::string dir = work_dir();
  const fs::path failures = fs::path(THROWKIT_BINARY_DIR) / "fuzz_failures";
  fs::create_directories(failures);
  const std::string input_path = (fs::path(dir) / ("input" + spec.extension)).string();
  std::cout << "fuzz " << spec.name << ": seed " << budget.seed << ", " << budget.seconds << " s or "
            << budget.iterations << " inputs, " << corpus.size() << " corpus files; the input being run is "
            << input_path << std::endl;
  install_signal_handlers();
  Watchdog dog(budget.input_seconds, budget.rss_mb);
  std::mt19937_64 rng(budget.seed);
  const auto t0 = Clock::now();

  auto run_one = [&](const std::string& bytes, const std::string& label) -> char {
    std::snprintf(g_current, sizeof g_current, "target %s, %s, seed %llu: input %s\n", spec.name.c_str(),
                  label.c_str(), static_cast<unsigned long long>(budget.seed), input_path.c_str());
    write_file(input_path, bytes);
    std::string problem;
    char outcome = 'a';
    const auto s0 = Clock::now();
    g_started_ms = now_ms();
    try {
      problem = spec.target(input_path, bytes);
      if (problem.empty()) ++res.accepted;
    } catch (const throwkit::Error& e) {
      if (std::string(e.what()).empty()) problem = "throwkit::Error with an empty message";
      ++res.errors;
      outcome = 'e';
    } catch (const std::exception& e) {
      problem = std::string("exception of another type (") + typeid(e).name() + "): " + e.what();
    } catch (...) {
      problem = "a non-std exception";
    }
    g_started_ms = -1;
    const double secs = std::chrono::duration<double>(Clock::now() - s0).count();
    res.slowest = std::max(res.slowest, secs);
    if (problem.empty() && secs > budget.input_seconds)
      problem = "took " + std::to_string(secs) + " s (bound " + std::to_string(budget.input_seconds) + " s)";
    ++res.inputs;
    if (!problem.empty()) {
      std::string tag = label;
      std::replace(tag.begin(), tag.end(), ' ', '-');
      const fs::path saved = failures / (spec.name + "-seed" + std::to_string(budget.seed) + "-" + tag + ".bin");
      write_file(saved.string(), bytes);
      res.findings.push_back(spec.name + " " + label + " (seed " + std::to_string(budget.seed) + "): " +
                             problem.substr(0, 600) + "; input saved to " + saved.string());
      std::cout << "fuzz FINDING: " << res.findings.back() << std::endl;
      outcome = 'f';
    }
    return outcome;
  };

  if (const char* one = std::getenv("THROWKIT_FUZZ_INPUT"); one && *one) {
    // reproduce one saved input (fuzz_failures/...): only it, no corpus, no mutations
    std::ifstream in(one, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    if (!in) throw std::runtime_error(std::string("fuzz: cannot read THROWKIT_FUZZ_INPUT=") + one);
    run_one(ss.str(), "input " + fs::path(one).filename().string());
    std::snprintf(g_current, sizeof g_current, "fuzz: no input running\n");
    return res;
  }
  for (const auto& [file, bytes] : corpus) res.corpus_outcomes.emplace_back(file, run_one(bytes, "corpus " + file));
  for (long i = 0; i < budget.iterations; ++i) {
    if (std::chrono::duration<double>(Clock::now() - t0).count() > budget.seconds) break;
    const auto& base = corpus[pick(rng, corpus.size())].second;
    const auto& other = corpus[pick(rng, corpus.size())].second;
    run_one(mutate(base, other, spec, rng), "iter" + std::to_string(i));
    if (res.findings.size() >= 20) break;
  }
  res.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  std::snprintf(g_current, sizeof g_current, "fuzz: no input running\n");
  std::cout << "fuzz " << spec.name << ": " << res.inputs << " inputs in " << res.seconds << " s ("
            << res.errors << " clear errors, " << res.accepted << " accepted, slowest " << res.slowest
            << " s), " << res.findings.size() << " findings" << std::endl;
  std::error_code ec;
  fs::remove_all(dir, ec);
  return res;
}

}  // namespace throwkit::fuzz
