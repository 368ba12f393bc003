// Seeded mutation fuzzing of the service's request handling: valid requests mutated by byte flips,
// truncation, insertions, huge numbers, deep nesting and type swaps. Every response must be one
// JSON object that serialises to one line, carries an "id" and either ok: true or an error object
// with a code and a message (never the code "internal", which marks an unanticipated failure);
// handle_line never throws. A failure prints the mutated input.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "throwkit/config.hpp"
#include "throwkit/service.hpp"

using namespace throwkit;
using nlohmann::json;

namespace {
const std::string kSrc = THROWKIT_SOURCE_DIR;

const std::vector<std::string> kSeeds = {
    R"({"op": "plan", "id": 1, "target": [0.9, 0.3, -0.2], "samples": false})",
    R"({"op": "plan", "id": "s", "target": [1.1, -0.4, -0.1], "state": {"q": [0, 0, 0, -1.5, 0, 1.8, 0.8], "qd": [0, 0, 0, 0, 0, 0, 0]}, "samples": false})",
    R"({"op": "replan", "id": 2, "from": {"plan": 1, "t": 0.05}, "target": [0.9, 0.35, -0.2], "samples": false})",
    R"({"op": "replan", "id": 3, "from": {"q": [0, 0, 0, -1.5, 0, 1.8, 0.8]}, "target": [0.8, 0.3, -0.2], "samples": false})",
    R"({"op": "simulate", "id": 4, "plan": 1, "perturbation": {"release_delay": 0.05, "box_offset": [0, 0, 0]}})",
    R"({"op": "info", "id": "i"})",
    R"({"op": "shutdown", "id": 5})",
};

const std::vector<std::string> kInserts = {"1e308", "-1e400", "1e-400", "123456789012345678901234567890", "NaN",
                                           "Infinity", "null", "true", "\"\\u0000\"", "\"\xff\xfe\"", "{}", "[]",
                                           "[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[", "\"op\"", ",", ":", "\"",
                                           "\\", "-", "0.", "18446744073709551616", "-9223372036854775809"};

std::string mutate(std::string s, std::mt19937& rng) {
  auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  const int kinds = 7;
  const int rounds = 1 + static_cast<int>(pick(3));
  for (int k = 0; k < rounds; ++k) {
    switch (pick(kinds)) {
      case 0:  // flip a byte
        if (!s.empty()) s[pick(s.size())] ^= static_cast<char>(1 << pick(8));
        break;
      case 1:  // truncate
        s.resize(pick(s.size() + 1));
        break;
      case 2:  // insert a token
        s.insert(pick(s.size() + 1), kInserts[pick(kInserts.size())]);
        break;
      case 3: {  // replace a number by a huge or odd one
        const std::size_t at = s.find_first_of("0123456789", pick(s.size() + 1));
        if (at != std::string::npos) s.replace(at, 1, kInserts[pick(5)]);
        break;
      }
      case 4: {  // deep nesting around the whole request or a value
        const std::size_t depth = 1 + pick(2000);
        s = "{\"op\": \"plan\", \"id\": 1, \"target\": " + std::string(depth, '[') + "0.9" + std::string(depth, ']') + "}";
        break;
      }
      case 5:  // duplicate a slice
        if (!s.empty()) {
          const std::size_t a = pick(s.size()), len = pick(s.size() - a + 1);
          s.insert(pick(s.size() + 1), s.substr(a, len));
        }
        break;
      default:  // random byte
        s.insert(pick(s.size() + 1), 1, static_cast<char>(pick(256)));
        break;
    }
  }
  return s;
}

// Empty when the response has the protocol's shape, else what is wrong.
std::string shape_problem(const json& r) {
  if (!r.is_object()) return "not an object";
  if (!r.contains("id")) return "no id";
  if (!r.contains("ok") || !r.at("ok").is_boolean()) return "no boolean ok";
  if (!r.contains("latency_ms") || !r.at("latency_ms").is_number()) return "no latency_ms";
  if (!r.at("ok").get<bool>()) {
    if (!r.contains("error") || !r.at("error").is_object()) return "error response without an error object";
    const json& e = r.at("error");
    if (!e.contains("code") || !e.at("code").is_string() || !e.contains("message") || !e.at("message").is_string())
      return "error object without code/message strings";
    if (e.at("message").get<std::string>().empty()) return "empty error message";
    if (e.at("code") == "internal") return "internal error (a request the service did not anticipate)";
  }
  const std::string line = response_line(r);
  if (line.find('\n') != std::string::npos) return "response spans several lines";
  if (json::parse(line, nullptr, false).is_discarded()) return "response line is not valid JSON";
  return "";
}

TEST(ServiceFuzz, EveryMutatedRequestGetsOneWellFormedResponse) {
  Config c = load_config(kSrc + "/configs/panda_ball.yaml");
  auto setup = make_setup(c, SetupOptions{.progress = false});
  ServiceOptions o;
  o.max_line_bytes = 4096;
  Service s(setup, load_planner_options(c), o);
  // the seeds themselves are well-formed and (but for simulate, which has no simulator here) answered
  for (const std::string& seed : kSeeds) {
    json r = s.handle_line(seed);
    ASSERT_EQ(shape_problem(r), "") << seed;
    if (seed.find("simulate") == std::string::npos) {
      EXPECT_TRUE(r.at("ok").get<bool>()) << seed << " -> " << r.dump();
    }
  }
  std::mt19937 rng(20261220);
  const int n = 3000;
  int errors = 0, answered = 0;
  for (int i = 0; i < n; ++i) {
    const std::string input = mutate(kSeeds[static_cast<std::size_t>(i) % kSeeds.size()], rng);
    json r;
    try {
      r = s.handle_line(input);
    } catch (const std::exception& e) {
      FAIL() << "iteration " << i << ": handle_line threw " << e.what() << " on input: " << input;
    }
    const std::string problem = shape_problem(r);
    ASSERT_EQ(problem, "") << "iteration " << i << " input: " << input << "\nresponse: " << response_line(r);
    (r.at("ok").get<bool>() ? answered : errors)++;
  }
  // The mutations must exercise both paths (otherwise the fuzzer tests nothing).
  EXPECT_GT(errors, n / 4);
  EXPECT_GT(answered, 10);
  std::cout << "fuzz: " << n << " mutated requests, " << answered << " answered, " << errors << " errors\n";
}

}  // namespace
