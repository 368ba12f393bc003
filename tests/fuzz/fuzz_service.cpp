// The server's plan-request parser (throwkit::Service::handle_line) under the seeded-mutation
// driver (moved here from tests/integration/test_service_fuzz.cpp; the invariant is the same):
// every response must be one JSON object that serialises to one line, carries an "id" and either
// ok: true or an error object with a code and a non-empty message (never the code "internal",
// which marks an unanticipated failure); handle_line never throws. Corpus: corpus/service/.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "fuzz_driver.hpp"
#include "throwkit/config.hpp"
#include "throwkit/error.hpp"
#include "throwkit/service.hpp"

using namespace throwkit;
using nlohmann::json;

namespace {
const std::string kSrc = THROWKIT_SOURCE_DIR;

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
  auto service = std::make_shared<Service>(setup, load_planner_options(c), o);

  fuzz::FuzzSpec spec;
  spec.name = "service";
  spec.extension = ".json";
  spec.dictionary = {"1e308", "-1e400", "1e-400", "123456789012345678901234567890", "NaN", "Infinity", "null",
                     "true", "\"\\u0000\"", "\"\xff\xfe\"", "{}", "[]", "[[[[[[[[[[", "\"op\"", ",", ":", "\"",
                     "\\", "-", "0.", "18446744073709551616", "-9223372036854775809", "\"plan\"", "\"replan\"",
                     "\"simulate\"", "\"target\"", "\"state\"", "[", "{\"a\":"};
  spec.text = false;  // one request per line: line mutations would make several requests
  spec.target = [service](const std::string&, const std::string& bytes) -> std::string {
    const json r = service->handle_line(bytes);
    const std::string problem = shape_problem(r);
    if (!problem.empty()) return problem + "; response: " + response_line(r).substr(0, 400);
    // a clear error response counts as the driver's "clear error"
    if (!r.at("ok").get<bool>()) throw Error(r.at("error").at("message").get<std::string>());
    return "";
  };
  const auto res = fuzz::run_fuzz(spec, fuzz::FuzzBudget::from_env());
  for (const auto& f : res.findings) ADD_FAILURE() << f;
  for (const auto& [file, outcome] : res.corpus_outcomes) {
    if (file.rfind("good-", 0) == 0) {
      EXPECT_EQ(outcome, 'a') << "corpus/service/" << file << " should be answered";
    }
    if (file.rfind("bad-", 0) == 0) {
      EXPECT_EQ(outcome, 'e') << "corpus/service/" << file << " should be a clear error";
    }
  }
  // The mutations must exercise both paths (otherwise the fuzzer tests nothing).
  EXPECT_GT(res.errors, res.inputs / 4);
  EXPECT_GT(res.accepted, 3);
}

}  // namespace
