#pragma once
// Seeded-mutation fuzzing of throwkit's readers (issue 24, deliverable 2). GCC has no libFuzzer,
// so the driver is a plain loop: every corpus file is run once as it is, then mutated inputs
// (byte flips, truncations, tokens of a per-target dictionary, duplicated/deleted lines, splices
// of two corpus files, a target-specific fix-up such as a recomputed cache checksum) until the
// iteration or time budget is spent. The sequence of inputs depends only on the seed and the
// corpus, so a failure is reproduced by the same seed and iteration count.
//
// Invariant (checked by each target, see fuzz_targets.hpp): the reader either throws
// throwkit::Error with a non-empty message or returns a valid, usable object; any other
// exception, a crash, a per-input time above the bound or a resident size above the bound is a
// finding. The input being run is always on disk (its path is printed at the start); a finding
// copies it to <failures>/<target>-seed<S>-iter<I>.bin and prints that path, the seed and the
// iteration. A crash (signal) prints the same from the signal handler; under ASan, ASan's report
// comes first and the SIGABRT handler then names the input.
//
// Budget (environment):
//   THROWKIT_FUZZ_SECONDS     time per target (default 3; the CI value)
//   THROWKIT_FUZZ_ITERATIONS  mutated inputs per target at most (default 1000000: time-bound)
//   THROWKIT_FUZZ_SEED        seed (default 20261222)
//   THROWKIT_FUZZ_INPUT_SECONDS  per-input time bound (default 10; a finding above it)
//   THROWKIT_FUZZ_RSS_MB      resident-size bound of the process (default 2048; abort above it)
//   THROWKIT_FUZZ_INPUT       a saved input: run only it (with --gtest_filter=<its target's test>)
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace throwkit::fuzz {

/// Runs one input; returns "" when the invariant holds, else what is wrong. May throw: any
/// exception escaping is a finding (the driver names its type).
using Target = std::function<std::string(const std::string& input_path, const std::string& bytes)>;
/// Post-processing of a mutated input (e.g. recompute a checksum); may be empty.
using Fixup = std::function<void(std::string& bytes, std::mt19937_64& rng)>;

struct FuzzSpec {
  std::string name;                 ///< target name: corpus/<name>/, file names
  std::string extension;            ///< of the input file the reader is given (".yaml", ".urdf")
  std::vector<std::string> dictionary;  ///< tokens inserted or swapped for numbers
  Target target;
  Fixup fixup;
  double fixup_probability = 0;     ///< how often fixup is applied to a mutated input
  bool text = true;                 ///< line-level mutations apply
};

struct FuzzResult {
  long inputs = 0, errors = 0, accepted = 0;  ///< accepted: valid object returned
  std::vector<std::string> findings;          ///< one line each (with the saved input's path)
  /// Outcome of each corpus file as it is: 'a' accepted, 'e' clear error, 'f' finding.
  std::vector<std::pair<std::string, char>> corpus_outcomes;
  double seconds = 0, slowest = 0;
};

/// Budget from the environment (see the header comment).
struct FuzzBudget {
  double seconds = 3;
  long iterations = 1000000;
  std::uint64_t seed = 20261222;
  double input_seconds = 10;
  long rss_mb = 2048;
  static FuzzBudget from_env();
};

/// The checked-in corpus of a target (tests/fuzz/corpus/<name>/*), sorted by file name.
std::vector<std::pair<std::string, std::string>> load_corpus(const std::string& name);

/// One mutation round (1-4 mutations) of `s`; `other` is a second corpus input for splices.
std::string mutate(const std::string& s, const std::string& other, const FuzzSpec& spec, std::mt19937_64& rng);

/// Runs the corpus and the mutated inputs; never throws for a finding (they are in the result).
FuzzResult run_fuzz(const FuzzSpec& spec, const FuzzBudget& budget);

/// Folder for the inputs being run and the failures (under the build folder).
std::string work_dir();

/// A plain number dictionary shared by the text targets: huge, tiny, NaN, inf, negative, zero.
const std::vector<std::string>& number_tokens();

}  // namespace throwkit::fuzz
