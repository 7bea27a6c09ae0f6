// The plugin host's failure modes: each broken library is reported by path and
// reason, and the others still load.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "surfscout/host/config.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sdk/interfaces/sampler.hpp"
#include "surfscout/sdk/plugin_api.hpp"
#include "test_sampler.hpp"

namespace surfscout {
namespace {

using testing::HasSubstr;

const std::string kDir = SURFSCOUT_TEST_PLUGIN_DIR;

std::string lib(const std::string& name) { return kDir + "/lib" + name + ".so"; }

const LoadError* errorFor(const PluginHost& host, const std::string& path) {
  for (const auto& e : host.errors()) {
    if (e.path.find(path) != std::string::npos) return &e;
  }
  return nullptr;
}

TEST(PluginHost, LoadsAGoodLibraryAndCreatesItsPlugin) {
  PluginHost host;
  ASSERT_TRUE(host.loadLibrary(lib("test_good")));
  const PluginInfo* info = host.registry().find("sampler", "test_sampler");
  ASSERT_NE(info, nullptr);
  EXPECT_THAT(info->library, HasSubstr("libtest_good.so"));
  auto sampler =
      host.registry().create<Sampler>(defaultChoice(host.registry(), "sampler", "test_sampler"));
  ASSERT_NE(sampler, nullptr);
}

TEST(PluginHost, UnknownPluginNameListsTheKnownOnes) {
  PluginHost host;
  ASSERT_TRUE(host.loadLibrary(lib("test_good")));
  try {
    host.registry().create<Sampler>(PluginChoice{"test_sampeler", nullptr});
    FAIL() << "expected RegistryError";
  } catch (const RegistryError& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown sampler plugin 'test_sampeler'"));
    EXPECT_THAT(e.what(), HasSubstr("known: test_sampler"));
  }
}

TEST(PluginHost, UnknownNameOfAnInterfaceWithNoPlugins) {
  PluginHost host;
  EXPECT_THROW(defaultChoice(host.registry(), "planner", "sbe"), RegistryError);
  try {
    defaultChoice(host.registry(), "planner", "sbe");
  } catch (const RegistryError& e) {
    EXPECT_THAT(e.what(), HasSubstr("(none loaded)"));
  }
}

TEST(PluginHost, AbiMismatchIsReportedWithBothVersions) {
  PluginHost host;
  EXPECT_FALSE(host.loadLibrary(lib("test_abi_mismatch")));
  ASSERT_EQ(host.errors().size(), 1u);
  EXPECT_THAT(host.errors()[0].path, HasSubstr("libtest_abi_mismatch.so"));
  EXPECT_THAT(host.errors()[0].reason, HasSubstr("ABI version 999"));
  EXPECT_THAT(host.errors()[0].reason, HasSubstr("core's " + std::to_string(kPluginAbiVersion)));
}

TEST(PluginHost, MissingRegistrationSymbolIsReported) {
  PluginHost host;
  EXPECT_FALSE(host.loadLibrary(lib("test_missing_register")));
  EXPECT_THAT(host.errors().at(0).reason, HasSubstr("missing symbol surfscout_register_plugins"));
}

TEST(PluginHost, ThrowingRegistrationKeepsNoneOfTheLibrarysPlugins) {
  PluginHost host;
  EXPECT_FALSE(host.loadLibrary(lib("test_throwing_register")));
  EXPECT_THAT(host.errors().at(0).reason, HasSubstr("license server unreachable"));
  EXPECT_EQ(host.registry().find("sampler", "half_registered"), nullptr);
}

TEST(PluginHost, MisspelledInterfaceIsRefused) {
  PluginHost host;
  EXPECT_FALSE(host.loadLibrary(lib("test_bad_interface")));
  EXPECT_THAT(host.errors().at(0).reason, HasSubstr("unknown interface 'samplr'"));
}

TEST(PluginHost, BrokenFileIsReportedByDlopen) {
  PluginHost host;
  EXPECT_FALSE(host.loadLibrary(lib("not_a_library")));
  EXPECT_THAT(host.errors().at(0).reason, HasSubstr("dlopen failed"));
}

TEST(PluginHost, MissingFileIsReported) {
  PluginHost host;
  EXPECT_FALSE(host.loadLibrary(kDir + "/libnothing_here.so"));
  EXPECT_THAT(host.errors().at(0).reason, HasSubstr("dlopen failed"));
}

TEST(PluginHost, DuplicateNameAcrossLibrariesIsRefusedAndNamesTheFirst) {
  PluginHost host;
  ASSERT_TRUE(host.loadLibrary(lib("test_good")));
  EXPECT_FALSE(host.loadLibrary(lib("test_duplicate_rrt")));
  EXPECT_THAT(host.errors().at(0).reason, HasSubstr("duplicate sampler plugin 'test_sampler'"));
  EXPECT_THAT(host.errors().at(0).reason, HasSubstr("libtest_good.so"));
  EXPECT_THAT(host.registry().find("sampler", "test_sampler")->library,
              HasSubstr("libtest_good.so"));
}

TEST(PluginHost, ADirectoryWithBrokenLibrariesStillLoadsTheGoodOnes) {
  PluginHost host;
  host.loadDirectory(kDir);
  EXPECT_NE(host.registry().find("sampler", "test_sampler"), nullptr);
  EXPECT_NE(errorFor(host, "libtest_abi_mismatch.so"), nullptr);
  EXPECT_NE(errorFor(host, "libtest_missing_register.so"), nullptr);
  EXPECT_NE(errorFor(host, "libtest_throwing_register.so"), nullptr);
  EXPECT_NE(errorFor(host, "libnot_a_library.so"), nullptr);
  // libtest_duplicate_rrt.so sorts before libtest_good.so, so the clash is the good one's.
  EXPECT_NE(errorFor(host, "libtest_good.so"), nullptr);
}

TEST(PluginHost, MissingDirectoryIsReported) {
  PluginHost host;
  host.loadDirectory(kDir + "/no_such_folder");
  ASSERT_EQ(host.errors().size(), 1u);
  EXPECT_THAT(host.errors()[0].reason, HasSubstr("does not exist"));
}

TEST(PluginHost, LoadingTheSameLibraryTwiceIsHarmless) {
  PluginHost host;
  ASSERT_TRUE(host.loadLibrary(lib("test_good")));
  ASSERT_TRUE(host.loadLibrary(kDir + "/../test_plugins/libtest_good.so"));
  EXPECT_TRUE(host.errors().empty());
  EXPECT_EQ(host.loadedLibraries().size(), 1u);
}

TEST(PluginHost, DefaultPluginDirSitsBesideTheCoreLibrary) {
  EXPECT_EQ(std::filesystem::weakly_canonical(PluginHost::defaultPluginDir()),
            std::filesystem::weakly_canonical(SURFSCOUT_PLUGIN_DIR));
}

// The message of the Error that `act` throws on a fresh Subject, or "no error".
template <class Error, class Subject>
std::string errorOn(const std::function<void(Subject&)>& act) {
  try {
    Subject subject;
    act(subject);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

// A plugin author's declaration mistakes fail at registration, where the host
// names the library, not later as the user's config error.
std::string declarationError(const std::function<void(ParamSpecs&)>& declare) {
  return errorOn<ParamError>(declare);
}

TEST(ParamDeclarations, DefaultsMustKeepTheirOwnRules) {
  EXPECT_EQ(declarationError([](auto& s) { s.real("step_m", 50, 0.1, 10, "m", ""); }),
            "parameter 'step_m': default 50 breaks its own rule (expected a finite number in "
            "[0.1, 10] m)");
  EXPECT_THAT(declarationError([](auto& s) { s.integer("count", -5, 1, 100, "", ""); }),
              HasSubstr("parameter 'count': default -5 breaks its own rule"));
  EXPECT_THAT(declarationError([](auto& s) { s.real("x", std::nan(""), {}, {}, "", ""); }),
              HasSubstr("default nan breaks its own rule"));
  EXPECT_THAT(declarationError([](auto& s) {
                s.text("mode", "bogus", {"a", "b"}, "");
              }),
              HasSubstr("default 'bogus' breaks its own rule (expected one of {a, b})"));
  EXPECT_THAT(declarationError([](auto& s) {
                s.list("p", {1, 2}, 3, {}, {}, "m", "");
              }),
              HasSubstr("default [1, 2] breaks its own rule"));
  EXPECT_THAT(declarationError([](auto& s) {
                s.list("p", {1, 20, 3}, 3, 0, 10, "m", "");
              }),
              HasSubstr("default [1, 20, 3] breaks its own rule"));
  EXPECT_EQ(declarationError([](auto& s) { s.real("step_m", 5, 10, 1, "m", ""); }),
            "parameter 'step_m': min 10 is above max 1");
  EXPECT_THAT(declarationError([](auto& s) { s.list("box_m", {}, 3, {}, {}, "m", ""); }),
              HasSubstr("default [] breaks its own rule (expected a list of 3 finite numbers m)"));
  EXPECT_EQ(declarationError([](auto& s) { s.list("box_m", {}, 0, {}, {}, "m", ""); }), "no error");
}

TEST(ParamDeclarations, NamesAreConfigKeys) {
  for (const std::string name : {"step size", "a.b", "2fast", ""}) {
    EXPECT_THAT(declarationError([&](auto& s) { s.boolean(name, true, ""); }),
                HasSubstr("expected letters, digits and '_'"))
        << name;
  }
  EXPECT_EQ(declarationError([](auto& s) { s.boolean("max_range_m2", true, ""); }), "no error");
}

std::string registrationError(const std::function<void(Registry&)>& add) {
  return errorOn<RegistryError>(add);
}

std::unique_ptr<Sampler> makeSampler(const ParamSet&) {
  return std::make_unique<test::RootOnlySampler>();
}

TEST(Registry, RefusesNamesAndNestedPluginsThatCannotWork) {
  EXPECT_THAT(registrationError([](Registry& r) {
                r.add<Sampler>("my sampler.v2", "", ParamSpecs(), makeSampler);
              }),
              HasSubstr("sampler plugin name 'my sampler.v2': expected letters, digits and '_'"));
  EXPECT_THAT(registrationError([](Registry& r) {
                ParamSpecs specs;
                specs.plugin("inner", "smapler", "rrt", "");
                r.add<Sampler>("outer", "", specs, makeSampler);
              }),
              HasSubstr("sampler plugin 'outer': parameter 'inner': unknown interface 'smapler'"));
  EXPECT_THAT(registrationError([](Registry& r) {
                ParamSpecs specs;
                specs.plugin("inner", "sampler", "outer", "");
                r.add<Sampler>("outer", "", specs, makeSampler);
              }),
              HasSubstr("parameter 'inner': defaults to the plugin itself"));
}

TEST(Registry, DefaultsThatNestInACycleAreAnErrorNotARecursion) {
  Registry registry;
  ParamSpecs a, b;
  a.plugin("next", "sampler", "b", "");
  b.plugin("next", "sampler", "a", "");
  registry.add<Sampler>("a", "", a, makeSampler);
  registry.add<Sampler>("b", "", b, makeSampler);
  try {
    defaultChoice(registry, "sampler", "a");
    FAIL() << "expected a RegistryError";
  } catch (const RegistryError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("nest without end (sampler 'a' -> sampler 'b' -> sampler 'a')"));
  }
}

TEST(Registry, AFactoryReturningNullIsNamed) {
  Registry registry;
  registry.add<Sampler>("null_sampler", "", ParamSpecs(),
                        [](const ParamSet&) { return std::unique_ptr<Sampler>(); });
  try {
    registry.create<Sampler>(defaultChoice(registry, "sampler", "null_sampler"));
    FAIL() << "expected a RegistryError";
  } catch (const RegistryError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("the factory of sampler plugin 'null_sampler' returned no object"));
  }
}

}  // namespace
}  // namespace surfscout
