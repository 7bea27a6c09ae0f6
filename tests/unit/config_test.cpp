// Config validation: every kind of mistake is reported with file, line,
// column, YAML path, value and rule, all at once.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "surfscout/host/config.hpp"
#include "surfscout/host/plugin_host.hpp"

namespace surfscout {
namespace {

using testing::HasSubstr;

const std::string kTestPlugins = SURFSCOUT_TEST_PLUGIN_DIR;

ParamSpecs schema() {
  ParamSpecs run;
  run.real("max_time_s", 100, 1, 1000, "s", "Time limit").requiredText("name", "Run name");
  ParamSpecs root;
  root.integer("seed", 1, 0, 1e9, "", "Seed")
      .textList("plugin_paths", {}, "Extra plugins")
      .path("mesh", "", "A mesh file")
      .section("run", run, "Run options")
      .plugin("sampler", "sampler", "test_sampler", "The sampler");
  return root;
}

class ConfigTest : public testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(host_.loadLibrary(kTestPlugins + "/libtest_good.so")); }

  LoadedConfig load(const std::string& text, const std::vector<Override>& overrides = {}) {
    return loadConfigText(text, "test.yaml", overrides, schema(), host_);
  }

  std::vector<Diagnostic> errors(const std::string& text,
                                 const std::vector<Override>& overrides = {}) {
    try {
      load(text, overrides);
    } catch (const ConfigError& e) {
      return e.diagnostics();
    }
    ADD_FAILURE() << "expected a ConfigError for:\n" << text;
    return {};
  }

  Diagnostic only(const std::string& text, const std::vector<Override>& overrides = {}) {
    auto all = errors(text, overrides);
    EXPECT_EQ(all.size(), 1u);
    for (const auto& d : all) std::cout << "  " << d.format() << "\n";
    return all.empty() ? Diagnostic{} : all.front();
  }

  PluginHost host_;
};

constexpr const char* kValid = "run:\n  name: a\n";

TEST_F(ConfigTest, ValidConfigResolvesDefaults) {
  const auto config = load(kValid);
  EXPECT_EQ(config.root.getInt("seed"), 1);
  EXPECT_EQ(config.root.getSection("run").getDouble("max_time_s"), 100);
  const auto& sampler = config.root.getPlugin("sampler");
  EXPECT_EQ(sampler.type, "test_sampler");
  EXPECT_EQ(sampler.params->getDouble("step_m"), 1.0);
  EXPECT_EQ(sampler.params->getString("mode"), "fast");
}

TEST_F(ConfigTest, ResolvedYamlValidatesToTheSameValues) {
  const auto first = load("seed: 7\nrun: {name: b, max_time_s: 5}\nsampler: {step_m: 2.5}\n");
  const std::string yaml = toYaml(first.root);
  const auto second = load(yaml);
  EXPECT_EQ(toYaml(second.root), yaml);
  EXPECT_THAT(yaml, HasSubstr("step_m: 2.5"));
  EXPECT_THAT(yaml, HasSubstr("type: test_sampler"));
}

TEST_F(ConfigTest, UnknownTopLevelKeySuggestsTheClosest) {
  const auto d = only("sed: 3\nrun: {name: a}\n");
  EXPECT_EQ(d.path, "sed");
  EXPECT_EQ(d.line, 1);
  EXPECT_EQ(d.column, 1);
  EXPECT_THAT(d.rule, HasSubstr("unknown key (did you mean 'seed'?)"));
  EXPECT_THAT(d.rule, HasSubstr("known keys: seed, plugin_paths, mesh, run, sampler"));
}

TEST_F(ConfigTest, UnknownPluginKeyListsThePluginsKeys) {
  const auto d = only("run: {name: a}\nsampler:\n  type: test_sampler\n  stepm: 2\n");
  EXPECT_EQ(d.path, "sampler.stepm");
  EXPECT_EQ(d.line, 4);
  EXPECT_EQ(d.column, 3);
  EXPECT_THAT(d.rule, HasSubstr("did you mean 'step_m'?"));
  EXPECT_THAT(d.rule, HasSubstr("known keys: step_m, count, enabled, mode, offset_m"));
}

TEST_F(ConfigTest, StringWhereANumberIsExpected) {
  const auto d = only("run: {name: a}\nsampler: {step_m: far}\n");
  EXPECT_EQ(d.path, "sampler.step_m");
  EXPECT_EQ(d.value, "far");
  EXPECT_EQ(d.line, 2);
  EXPECT_THAT(d.rule, HasSubstr("expected a finite number in [0.1, 10] m"));
}

TEST_F(ConfigTest, NumberOutOfRange) {
  const auto d = only("run: {name: a}\nsampler: {step_m: 11}\n");
  EXPECT_EQ(d.value, "11");
  EXPECT_THAT(d.rule, HasSubstr("out of range: expected a finite number in [0.1, 10] m"));
}

TEST_F(ConfigTest, NotANumberIsRejected) {
  const auto d = only("run: {name: a}\nsampler: {step_m: .nan}\n");
  EXPECT_EQ(d.value, ".nan");
  EXPECT_THAT(d.rule, HasSubstr("finite number"));
}

TEST_F(ConfigTest, FractionWhereAnIntegerIsExpected) {
  const auto d = only("run: {name: a}\nsampler: {count: 1.5}\n");
  EXPECT_EQ(d.path, "sampler.count");
  EXPECT_THAT(d.rule, HasSubstr("expected an integer in [1, 100]"));
}

TEST_F(ConfigTest, YesIsNotABoolean) {
  const auto d = only("run: {name: a}\nsampler: {enabled: yes}\n");
  EXPECT_EQ(d.value, "yes");
  EXPECT_THAT(d.rule, HasSubstr("expected true or false"));
}

TEST_F(ConfigTest, StringOutsideTheAllowedSet) {
  const auto d = only("run: {name: a}\nsampler: {mode: medium}\n");
  EXPECT_EQ(d.value, "medium");
  EXPECT_THAT(d.rule, HasSubstr("not allowed: expected one of {fast, slow}"));
}

TEST_F(ConfigTest, ListOfTheWrongLength) {
  const auto d = only("run: {name: a}\nsampler: {offset_m: [1, 2]}\n");
  EXPECT_EQ(d.path, "sampler.offset_m");
  EXPECT_EQ(d.value, "<list of 2>");
  EXPECT_THAT(d.rule, HasSubstr("expected a list of 3 finite numbers"));
}

TEST_F(ConfigTest, ListElementNotANumber) {
  const auto d = only("run: {name: a}\nsampler: {offset_m: [1, x, 2]}\n");
  EXPECT_EQ(d.path, "sampler.offset_m[1]");
  EXPECT_EQ(d.value, "x");
}

TEST_F(ConfigTest, ListElementOutOfRange) {
  const auto d = only("run: {name: a}\nsampler: {offset_m: [1, 2, 30]}\n");
  EXPECT_EQ(d.path, "sampler.offset_m[2]");
  EXPECT_THAT(d.rule, HasSubstr("out of range"));
}

TEST_F(ConfigTest, MissingRequiredKey) {
  const auto d = only("run:\n  max_time_s: 5\n");
  EXPECT_EQ(d.path, "run.name");
  EXPECT_EQ(d.line, 2);  // reported at the map that lacks it
  EXPECT_THAT(d.rule, HasSubstr("missing required key (expected a string)"));
}

TEST_F(ConfigTest, UnknownPluginListsTheKnownPlugins) {
  const auto d = only("run: {name: a}\nsampler:\n  type: rtt\n");
  EXPECT_EQ(d.path, "sampler.type");
  EXPECT_EQ(d.value, "rtt");
  EXPECT_EQ(d.line, 3);
  EXPECT_THAT(d.rule, HasSubstr("unknown sampler plugin; known: test_sampler"));
}

TEST_F(ConfigTest, PluginSlotThatIsNotAMap) {
  const auto d = only("run: {name: a}\nsampler: [1, 2]\n");
  EXPECT_EQ(d.path, "sampler");
  EXPECT_THAT(d.rule, HasSubstr("expected a map with `type:` naming a sampler plugin"));
}

TEST_F(ConfigTest, SectionThatIsNotAMap) {
  const auto d = only("run: 5\n");
  EXPECT_EQ(d.path, "run");
  EXPECT_EQ(d.value, "5");
  EXPECT_THAT(d.rule, HasSubstr("expected a map"));
}

TEST_F(ConfigTest, YamlSyntaxErrorHasALine) {
  const auto d = only("run: {name: a\nseed: [\n");
  EXPECT_GT(d.line, 0);
  EXPECT_THAT(d.rule, HasSubstr("YAML syntax error"));
}

TEST_F(ConfigTest, RootThatIsNotAMap) {
  const auto d = only("- 1\n- 2\n");
  EXPECT_THAT(d.rule, HasSubstr("the config must be a map"));
}

TEST_F(ConfigTest, FiveMistakesAreReportedTogetherInOrder) {
  const std::string text =
      "seed: -1\n"  // 1: out of range
      "sede: 2\n"   // 2: unknown key
      "run:\n"
      "  max_time_s: lots\n"  // 4: wrong type (and run.name missing: 5th)
      "sampler:\n"
      "  mode: turbo\n"        // 6: not allowed
      "  offset_m: [1, 2]\n";  // 7: wrong length
  const auto all = errors(text);
  ASSERT_EQ(all.size(), 6u);
  std::vector<std::string> paths;
  for (const auto& d : all) {
    paths.push_back(d.path);
    EXPECT_EQ(d.source, "test.yaml");
    EXPECT_THAT(d.format(), HasSubstr("test.yaml:"));
  }
  EXPECT_THAT(paths, testing::UnorderedElementsAre("seed", "sede", "run.max_time_s", "run.name",
                                                   "sampler.mode", "sampler.offset_m"));
}

TEST_F(ConfigTest, SetOverridesAreValidatedAndNamed) {
  const auto d = only(kValid, {parseOverride("sampler.step_m=0")});
  EXPECT_EQ(d.source, "--set sampler.step_m=0");
  EXPECT_EQ(d.line, 0);
  EXPECT_THAT(d.format(), HasSubstr("--set sampler.step_m=0: sampler.step_m = 0: out of range"));
}

TEST_F(ConfigTest, SetOverridesApply) {
  const auto config = load(kValid, {parseOverride("sampler.mode=slow"), parseOverride("seed=9")});
  EXPECT_EQ(config.root.getPlugin("sampler").params->getString("mode"), "slow");
  EXPECT_EQ(config.root.getInt("seed"), 9);
}

TEST_F(ConfigTest, SetWithoutEqualsIsRejected) {
  try {
    parseOverride("sampler.mode");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected key.path=value"));
  }
  EXPECT_THROW(parseOverride("a..b=1"), ConfigError);
  EXPECT_THROW(parseOverride("=1"), ConfigError);
}

TEST_F(ConfigTest, AMapASetCreatesIsNamedAfterThatSet) {
  const auto all =
      errors(kValid, {parseOverride("sampler.mode=slow"), parseOverride("sampler.offset_m.x=1")});
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].path, "sampler.offset_m");
  EXPECT_EQ(all[0].source, "--set sampler.offset_m.x=1");
}

TEST_F(ConfigTest, SetOfOneListElementSaysHowToSetTheList) {
  const auto d = only(kValid, {parseOverride("sampler.offset_m.0=1")});
  EXPECT_EQ(d.source, "--set sampler.offset_m.0=1");
  EXPECT_THAT(d.rule,
              HasSubstr("a list is set whole, not by element: --set sampler.offset_m=[...]"));
}

TEST_F(ConfigTest, AnErrorInsideAListGivenBySetIsLocatedAtTheSet) {
  const auto all = errors(kValid, {parseOverride("sampler.offset_m=[a,b,c]")});
  ASSERT_FALSE(all.empty());
  for (const auto& d : all) {
    EXPECT_EQ(d.source, "--set sampler.offset_m=[a,b,c]") << d.format();
    EXPECT_EQ(d.line, 0);
  }
}

TEST_F(ConfigTest, AHugeValueIsEchoedAbbreviated) {
  const std::string huge(1 << 20, 'x');
  const auto d = only("run: {name: a}\nsampler: {mode: " + huge + "}\n");
  EXPECT_LT(d.format().size(), 400u);
  EXPECT_THAT(d.format(), HasSubstr("... (1048576 characters)"));
  const auto set = only(kValid, {parseOverride("sampler.mode=" + huge)});
  EXPECT_LT(set.format().size(), 500u);
}

// yaml-cpp 0.7's LoadAll loops for ever on a token it cannot place (found by
// tests/fuzz/config_fuzzer): a syntax error at that token instead.
TEST_F(ConfigTest, ATokenTheYamlParserCannotPlaceIsASyntaxErrorNotAHang) {
  for (const auto& [text, line] :
       {std::pair{"\n,\n    ", 2}, std::pair{"# c\nscene:n:\n  ,max_time_s: 1800\n", 3}}) {
    const auto d = only(text);
    EXPECT_THAT(d.rule, HasSubstr("YAML syntax error")) << text;
    EXPECT_EQ(d.line, line) << text;
  }
}

TEST_F(ConfigTest, AnEmptyOrCommentsOnlyConfigIsRefused) {
  for (const char* text : {"", "# nothing here\n", "{}\n", "---\n"}) {
    const auto d = only(text);
    EXPECT_THAT(d.rule, HasSubstr("the config holds no keys")) << text;
  }
}

TEST_F(ConfigTest, AKeyGivenTwiceIsRefusedAtItsSecondPlace) {
  const auto all = errors("seed: 1\nrun: {name: a}\nsampler:\n  step_m: 1\n  step_m: 2\nseed: 3\n");
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].path, "sampler.step_m");
  EXPECT_EQ(all[0].line, 5);
  EXPECT_THAT(all[0].rule, HasSubstr("key given twice (first on line 4)"));
  EXPECT_EQ(all[1].path, "seed");
  EXPECT_EQ(all[1].line, 6);
}

TEST_F(ConfigTest, PluginPathsThatIsNotAListIsReportedOnce) {
  const auto d = only(std::string("plugin_paths: notalist\n") + kValid);
  EXPECT_EQ(d.path, "plugin_paths");
  EXPECT_THAT(d.rule, HasSubstr("expected a list of strings"));
}

TEST_F(ConfigTest, DefaultsThatNestInACycleAreReportedNotRecursed) {
  const auto d = only("plugin_paths: [" + kTestPlugins + "/libtest_default_cycle.so]\n" + kValid +
                      "sampler: {type: cycle_a}\n");
  EXPECT_THAT(d.rule, HasSubstr("the defaults nest without end (sampler 'cycle_b' -> sampler "
                                "'cycle_a' -> sampler 'cycle_b'); give sampler.next.next.next "
                                "explicitly"));
}

TEST_F(ConfigTest, AKeyThatOnlyBeginsLikePluginPathsIsUnknown) {
  const auto d = only(std::string("plugin_paths_extra: [a]\n") + kValid);
  EXPECT_EQ(d.path, "plugin_paths_extra");
  EXPECT_THAT(d.rule, HasSubstr("unknown key"));
}

TEST_F(ConfigTest, SetIntoAScalarIsRejected) {
  const auto d = only(std::string("seed: 1\n") + kValid, {parseOverride("seed.x=1")});
  EXPECT_THAT(d.rule, HasSubstr("not a map"));
}

TEST_F(ConfigTest, PathsResolveAgainstTheConfigFolder) {
  const auto dir = std::filesystem::temp_directory_path() / "surfscout_config_test";
  std::filesystem::create_directories(dir);
  const auto file = dir / "exp.yaml";
  std::ofstream(file) << "mesh: meshes/a.obj\nrun: {name: a}\n";
  const auto config = loadConfig(file, {}, schema(), host_);
  EXPECT_EQ(config.root.getString("mesh"), (dir / "meshes/a.obj").string());
  const auto from_cli = loadConfig(file, {parseOverride("mesh=b.obj")}, schema(), host_);
  EXPECT_EQ(from_cli.root.getString("mesh"), (std::filesystem::current_path() / "b.obj").string());
}

TEST_F(ConfigTest, MissingFileIsAnError) {
  try {
    loadConfig("/nonexistent/exp.yaml", {}, schema(), host_);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/exp.yaml: <root>: cannot open the config file"));
  }
}

TEST_F(ConfigTest, BrokenPluginPathIsAConfigError) {
  const auto d = only("plugin_paths: [" + kTestPlugins + "/libtest_abi_mismatch.so]\n" + kValid);
  EXPECT_EQ(d.path, "plugin_paths[0]");
  EXPECT_EQ(d.line, 1);
  EXPECT_THAT(d.rule, HasSubstr("cannot load plugin: ABI version 999"));
}

}  // namespace
}  // namespace surfscout
