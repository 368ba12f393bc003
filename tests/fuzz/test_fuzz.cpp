// The reader fuzz targets (fuzz_targets.hpp) under the seeded-mutation driver (fuzz_driver.hpp):
// every corpus file as it is (good-*: must be accepted; bad-*: must be a clear error; the others
// either), then mutated inputs within the budget (THROWKIT_FUZZ_SECONDS, default 3 s per target).
// A finding fails the test naming the saved input and the seed.
//
//   test_fuzz --write-cache-corpus DIR   regenerates the cache corpus (after a format change)
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <iostream>

#include "fuzz_driver.hpp"
#include "fuzz_targets.hpp"

using namespace throwkit::fuzz;

namespace {

void check(const FuzzSpec& spec) {
  const FuzzResult res = run_fuzz(spec, FuzzBudget::from_env());
  for (const auto& f : res.findings) ADD_FAILURE() << f;
  if (std::getenv("THROWKIT_FUZZ_INPUT")) return;  // one input reproduced: no corpus, no counts
  for (const auto& [file, outcome] : res.corpus_outcomes) {
    if (file.rfind("good-", 0) == 0) {
      EXPECT_EQ(outcome, 'a') << "corpus/" << spec.name << "/" << file << " should be accepted";
    }
    if (file.rfind("bad-", 0) == 0) {
      EXPECT_EQ(outcome, 'e') << "corpus/" << spec.name << "/" << file << " should be a clear error";
    }
  }
  // both outcomes reached: the mutations neither only break the input nor never touch it
  EXPECT_GT(res.errors, 0);
  EXPECT_GT(res.accepted, 0);
}

FuzzSpec text_spec(const std::string& name, const std::string& ext, Target t, std::vector<std::string> extra) {
  FuzzSpec s;
  s.name = name;
  s.extension = ext;
  s.dictionary = number_tokens();
  s.dictionary.insert(s.dictionary.end(), extra.begin(), extra.end());
  s.target = std::move(t);
  return s;
}

const std::vector<std::string> kYamlTokens = {
    ": ", "\n", "\n  ", "- ", "[", "]", "{", "}", ",", "&a ", "*a", "<<: *a", "!!str ", "!!binary ", "? ",
    "'", "\"", "#", "~", "null", "true", "|\n  ", "---\n", "...\n", "\t", "%YAML 1.2\n", "\xff", "mass: ",
    "size: ", "urdf: ", "/dev/zero", "/tmp", "@SRC@/robots/panda/panda.urdf"};
const std::vector<std::string> kXmlTokens = {
    "<", ">", "/>", "</link>", "</joint>", "<link name=\"x\"/>", "<joint name=\"j\" type=\"revolute\">",
    "type=\"continuous\"", "type=\"prismatic\"", "type=\"floating\"", "<origin xyz=\"1e300 0 0\"/>",
    "<inertia ixx=\"-1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>", "<mass value=\"nan\"/>",
    "<axis xyz=\"0 0 0\"/>", "<!--", "-->", "<![CDATA[", "]]>", "&amp;", "&#0;", "<!DOCTYPE r [<!ENTITY e \"x\">]>",
    "&e;", "\"", " ", "<parent link=\"panda_link0\"/>", "<child link=\"panda_link1\"/>", "<sphere radius=\"1e9\"/>"};

TEST(Fuzz, ConfigReader) {
  check(text_spec("config", ".yaml", fuzz_config, kYamlTokens));
}
TEST(Fuzz, UrdfLoader) {
  check(text_spec("urdf", ".urdf", fuzz_urdf, kXmlTokens));
}
TEST(Fuzz, LimitsReader) {
  check(text_spec("limits", ".yaml", fuzz_limits, kYamlTokens));
}
TEST(Fuzz, ObjectLoader) {
  check(text_spec("object", ".yaml", fuzz_object, kYamlTokens));
}
TEST(Fuzz, CacheReader) {
  FuzzSpec s;
  s.name = "cache";
  s.extension = ".bin";
  s.text = false;
  s.target = fuzz_cache;
  s.fixup = fix_cache_checksum;
  s.fixup_probability = 0.8;  // most mutations get a valid checksum, so the payload parsers see them
  s.dictionary = {std::string(8, '\0'), std::string("\xff\xff\xff\xff\xff\xff\xff\x7f", 8),
                  std::string("\xff\xff\xff\xff", 4), std::string("\0\0\xc0\x7f", 4),
                  std::string("\0\0\0\0\0\0\xf8\x7f", 8), std::string("\0\0\0\0\0\0\xf0\x7f", 8),
                  std::string("\x01\0\0\0", 4), std::string("\0\0\0\x40", 4), "brt", "hedgehog", "THROWKIT"};
  check(s);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--write-cache-corpus") == 0) {
    write_cache_corpus(argv[2]);
    std::cout << "wrote the cache corpus to " << argv[2] << "\n";
    return 0;
  }
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
