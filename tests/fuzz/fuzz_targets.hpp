#pragma once
// The fuzz targets of tests/fuzz (the readers of issue 24). Each has the shape of a libFuzzer
// entry point's body: it takes one input (its bytes, already written to `path`, which the file
// readers are given) and checks the invariant: throwkit::Error with a non-empty message, or a
// valid, usable object. It returns "" when the invariant holds (or throws the Error), else what
// is wrong; any other exception escaping it is a finding. With clang, each can be wrapped as
//   extern "C" int LLVMFuzzerTestOneInput(const uint8_t* d, size_t n) {
//     std::string b(reinterpret_cast<const char*>(d), n); write b to a file p;
//     try { if (!fuzz_config(p, b).empty()) abort(); } catch (const throwkit::Error&) {} return 0; }
#include <random>
#include <string>

namespace throwkit::fuzz {

/// A config YAML ("@SRC@" in it stands for the source folder, so corpus files can name the
/// shipped robot and object files): load_config, then everything a Setup reads from it before
/// building (planner options, robot model, object, BRT parameters, the hedgehog's parameters).
std::string fuzz_config(const std::string& path, const std::string& bytes);
/// A URDF, with the Panda's limits YAML: load_robot_model, then FK, Jacobian and RNEA finite.
std::string fuzz_urdf(const std::string& path, const std::string& bytes);
/// A limits YAML, with the Panda's URDF.
std::string fuzz_limits(const std::string& path, const std::string& bytes);
/// An object YAML: load_object_model, values in their documented ranges.
std::string fuzz_object(const std::string& path, const std::string& bytes);
/// A cache file (BRT or hedgehog, key "fuzz"): cache_read is a miss with a reason (thrown as an
/// Error here) or a hit whose payload deserialises (else an Error) into a BRT / hedgehog whose
/// queries run and give finite or "not in tube" answers.
std::string fuzz_cache(const std::string& path, const std::string& bytes);
/// Recomputes the header's payload size (sometimes) and checksum of a cache file, so that
/// mutations of the payload reach the deserialisers.
void fix_cache_checksum(std::string& bytes, std::mt19937_64& rng);

/// Writes the cache corpus (tiny BRT and hedgehog, and their bad variants) into `dir`.
void write_cache_corpus(const std::string& dir);

}  // namespace throwkit::fuzz
