// The plugin ABI at the host boundary: every broken fixture is refused with a one-line
// message naming the instance (and the versions), the test plugins load and answer, bad
// outputs become errors, optional instances degrade to warnings, and libraries are shared
// by their instances.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include "pdrnav/aiding/heading_aid_loader.hpp"
#include "pdrnav/aiding/plugin_error.hpp"
#include "pdrnav/aiding/plugin_heading_aid.hpp"
#include "pdrnav/aiding/plugin_registry.hpp"
#include "pdrnav/common/error.hpp"

namespace pdrnav {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
const std::string kFixtures = PDRNAV_FIXTURE_DIR;
const std::string kPlugins = PDRNAV_PLUGIN_DIR;
// "1.1": this host's ABI, as the loader prints it; the fixtures are one major or minor off it.
const std::string kHostAbi = std::to_string(PDRNAV_ABI_MAJOR) + "." + std::to_string(PDRNAV_ABI_MINOR);
const std::string kWrongMajor = "plugin ABI " + std::to_string(PDRNAV_ABI_MAJOR + 1) + ".0, host ABI " + kHostAbi;

std::vector<std::unique_ptr<HeadingAid>> load(const std::string& yaml, std::vector<std::string>& warnings,
                                              PluginLogSink sink = {}) {
  const ConfigNode root = ConfigNode::parse(yaml, "mem.yaml");
  return load_heading_aids(root.child("aiding"), "", std::move(sink), warnings);
}
std::vector<std::unique_ptr<HeadingAid>> load(const std::string& yaml) {
  std::vector<std::string> warnings;
  auto aids = load(yaml, warnings);
  EXPECT_TRUE(warnings.empty());
  return aids;
}

std::string one_instance(const std::string& name, const std::string& body) {
  return "aiding:\n  instances:\n    " + name + ":\n" + body;
}
std::string fixture(const std::string& file) { return kFixtures + "/pdrnav_fixture_" + file + ".so"; }

// The error load() throws for a config, or "" when none.
template <class E = PluginError>
std::string load_error(const std::string& yaml) {
  try {
    load(yaml);
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << "in: " << (text)

Footfall some_footfall() {
  Footfall f;
  f.index = 3;
  f.t = 12.5;
  f.heading_rad = 1.0;
  return f;
}

TEST(PluginAbi, WrongMajorIsRefusedNamingBothVersions) {
  const std::string e = load_error(one_instance("old", "      library: " + fixture("wrong_major") + "\n"));
  EXPECT_HAS(e, "mem.yaml:4: heading aid 'old': ");
  EXPECT_HAS(e, kWrongMajor);
  EXPECT_EQ(e.find('\n'), std::string::npos);
}

TEST(PluginAbi, NewerMinorIsRefusedNamingBothVersions) {
  const std::string e = load_error(one_instance("future", "      library: " + fixture("newer_minor") + "\n"));
  EXPECT_HAS(e, "heading aid 'future'");
  EXPECT_HAS(e, "plugin ABI " + std::to_string(PDRNAV_ABI_MAJOR) + "." + std::to_string(PDRNAV_ABI_MINOR + 1) + ", host ABI " + kHostAbi);
  EXPECT_HAS(e, "needs a newer pdrnav");
}

TEST(PluginAbi, ShortStructSizeIsRefused) {
  const std::string e = load_error(one_instance("short", "      library: " + fixture("short_struct") + "\n"));
  EXPECT_HAS(e, "heading aid 'short'");
  EXPECT_HAS(e, "struct_size 24 is smaller than the ABI 1.0 descriptor");
}

TEST(PluginAbi, MissingEntryPointIsRefused) {
  const std::string e = load_error(one_instance("noentry", "      library: " + fixture("no_entry") + "\n"));
  EXPECT_HAS(e, "heading aid 'noentry'");
  EXPECT_HAS(e, "no entry point pdrnav_plugin_entry()");
}

// A contexts list that lacks its NULL is read up to its 64th entry and never beyond (the
// bound was checked after reading element 64: an ASan global-buffer-overflow).
TEST(PluginAbi, ContextsListWithoutItsNullIsBoundedAt64) {
  const auto lib = PluginLibrary::open(fixture("unterminated_contexts"));
  EXPECT_EQ(lib->info().contexts.size(), 64u);
  EXPECT_EQ(lib->info().contexts.back(), "outdoor");
}

TEST(PluginAbi, CreateThatThrowsIsReportedWithItsMessage) {
  std::vector<std::string> logged;
  std::vector<std::string> warnings;
  try {
    load(one_instance("boom", "      library: " + fixture("create_throws") + "\n"), warnings,
         [&](PluginLogLevel level, const std::string& instance, const std::string& m) {
           if (level == PluginLogLevel::error) logged.push_back(instance + ": " + m);
         });
    FAIL() << "create that throws was accepted";
  } catch (const PluginError& e) {
    EXPECT_EQ(e.instance(), "boom");
    EXPECT_HAS(std::string(e.what()), "heading aid 'boom': create failed");
    EXPECT_HAS(std::string(e.what()), "constructor failed on purpose");
  }
  ASSERT_EQ(logged.size(), 1u);
  EXPECT_EQ(logged[0], "boom: create: constructor failed on purpose");
}

TEST(PluginAbi, MissingLibrarySaysWhereItLooked) {
  const std::string e = load_error(one_instance("ghost", "      type: no-such-aid\n"));
  EXPECT_HAS(e, "heading aid 'ghost'");
  EXPECT_HAS(e, "pdrnav_no_such_aid.so; looked in: ");
  EXPECT_HAS(e, kPlugins);
  const std::string f = load_error(one_instance("ghost", "      library: /nonexistent/x.so\n"));
  EXPECT_HAS(f, "/nonexistent/x.so: no such file");
}

TEST(PluginAbi, TypeMustMatchTheLibrarysName) {
  const std::string e =
      load_error(one_instance("m", "      type: \"null\"\n      library: " + kPlugins + "/pdrnav_fixed_offset.so\n"));
  EXPECT_HAS(e, "declares plugin 'fixed-offset', but type is 'null'");
}

TEST(PluginAbi, TestPluginsReportTheirDescriptors) {
  PluginRegistry registry(PluginSearchPath::standard());
  const auto null = registry.for_type("null");
  EXPECT_EQ(null->info().name, "null");
  EXPECT_EQ(null->info().version, "1.0.0");
  EXPECT_EQ(null->info().license, "MIT");
  EXPECT_EQ(null->info().abi_major, 1u);
  EXPECT_EQ(null->info().abi_minor, static_cast<std::uint32_t>(PDRNAV_ABI_MINOR));
  EXPECT_TRUE(null->info().contexts.empty());
  EXPECT_FALSE(null->info().description.empty());
  const auto fixed = registry.for_type("fixed-offset");
  EXPECT_EQ(fixed->info().name, "fixed-offset");
  EXPECT_EQ(fixed->info().contexts, (std::vector<std::string>{"outdoor", "indoor", "tunnel"}));
  EXPECT_EQ(fixed->info().path, kPlugins + "/pdrnav_fixed_offset.so");
}

TEST(PluginAbi, NullPluginSaysNothing) {
  auto aids = load(one_instance("quiet", "      type: \"null\"\n"));
  ASSERT_EQ(aids.size(), 1u);
  EXPECT_EQ(aids[0]->instance_name(), "quiet");
  EXPECT_EQ(aids[0]->type(), "null");
  aids[0]->seed(0.5, 0.01);  // NULL seed / set_active are optional hooks
  aids[0]->set_active(true);
  const auto out = aids[0]->on_footfall(some_footfall(), {}, 1.0, 0.01, false, {});
  EXPECT_EQ(out.kind, HeadingOutput::Kind::none);
  ASSERT_EQ(out.values.size(), 1u);
  EXPECT_EQ(out.values[0].first, "footfalls");
  EXPECT_EQ(out.values[0].second, 1.0);
}

TEST(PluginAbi, FixedOffsetReturnsItsCorrection) {
  auto aids = load(one_instance("bias", "      type: fixed-offset\n      params: {offset_deg: -370, sigma_deg: 2}\n"));
  ASSERT_EQ(aids.size(), 1u);
  aids[0]->set_active(true);
  aids[0]->seed(90 * kDeg, 0.01);
  const std::vector<NavigatedSample> samples(7);
  const auto out = aids[0]->on_footfall(some_footfall(), samples, 1.0, 0.01, false, {});
  EXPECT_EQ(out.kind, HeadingOutput::Kind::heading_correction);
  EXPECT_NEAR(out.heading_rad, -10 * kDeg, 1e-12);  // wrapped to (-pi, pi]
  EXPECT_NEAR(out.variance_rad2, 4 * kDeg * kDeg, 1e-15);
  EXPECT_EQ(out.status, "active");
  ASSERT_EQ(out.values.size(), 3u);
  EXPECT_EQ(out.values[0].first, "offset_deg");
  EXPECT_NEAR(out.values[0].second, -370, 1e-9);
  EXPECT_EQ(out.values[1].second, 7.0);
  EXPECT_NEAR(out.values[2].second, 90, 1e-9);
}

TEST(PluginAbi, NanOutputIsAnErrorNamingTheInstance) {
  auto aids = load(one_instance("wild", "      library: " + fixture("misbehaving") + "\n      params: {mode: nan}\n"));
  ASSERT_EQ(aids.size(), 1u);
  try {
    aids[0]->on_footfall(some_footfall(), {}, 0.0, 0.01, false, {});
    FAIL() << "NaN accepted";
  } catch (const PluginError& e) {
    EXPECT_EQ(e.instance(), "wild");
    EXPECT_HAS(std::string(e.what()), "heading aid 'wild': (fixture-misbehaving) on_footfall returned a non-finite heading");
    EXPECT_HAS(std::string(e.what()), "at footfall 3 (t = 12.5 s)");
  }
}

TEST(PluginAbi, InfiniteVarianceIsAnError) {
  auto aids = load(one_instance("wild", "      library: " + fixture("misbehaving") + "\n      params: {mode: inf_variance}\n"));
  EXPECT_THROW(aids[0]->on_footfall(some_footfall(), {}, 0.0, 0.01, false, {}), PluginError);
}

TEST(PluginAbi, ExceptionsInCallsBecomeErrorsWithTheirMessage) {
  auto aids = load(one_instance("wild", "      library: " + fixture("misbehaving") + "\n      params: {mode: throw}\n"));
  try {
    aids[0]->on_footfall(some_footfall(), {}, 0.0, 0.01, false, {});
    FAIL() << "a throwing on_footfall passed";
  } catch (const PluginError& e) {
    EXPECT_HAS(std::string(e.what()), "heading aid 'wild'");
    EXPECT_HAS(std::string(e.what()), "on_footfall failed at footfall 3 (t = 12.5 s): on_footfall: on_footfall failed on purpose");
  }
  auto seeded = load(one_instance("s", "      library: " + fixture("misbehaving") + "\n      params: {mode: fail_seed}\n"));
  EXPECT_THROW(seeded[0]->seed(0.0, 0.01), PluginError);
}

TEST(PluginAbi, OptionalInstanceFailureIsAWarningAndLoadingGoesOn) {
  std::vector<std::string> warnings;
  auto aids = load(
      "aiding:\n  instances:\n"
      "    broken:\n      library: " + fixture("wrong_major") + "\n      optional: true\n"
      "    missing:\n      type: not-installed\n      optional: true\n"
      "    fixed:\n      type: fixed-offset\n",
      warnings);
  ASSERT_EQ(aids.size(), 1u);
  EXPECT_EQ(aids[0]->instance_name(), "fixed");
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_HAS(warnings[0], "mem.yaml:4: heading aid 'broken': ");
  EXPECT_HAS(warnings[0], kWrongMajor);
  EXPECT_HAS(warnings[1], "heading aid 'missing'");
  EXPECT_HAS(warnings[1], "optional instance: going on without it");
}

TEST(PluginAbi, InstancesOfOneLibraryShareOneHandleInAnyDestructionOrder) {
  for (int order = 0; order < 2; ++order) {
    auto aids = load(
        "aiding:\n  instances:\n"
        "    a:\n      type: fixed-offset\n      params: {offset_deg: 1}\n"
        "    b:\n      type: fixed-offset\n      params: {offset_deg: 2}\n");
    ASSERT_EQ(aids.size(), 2u);
    auto* a = dynamic_cast<PluginHeadingAid*>(aids[0].get());
    auto* b = dynamic_cast<PluginHeadingAid*>(aids[1].get());
    ASSERT_TRUE(a && b);
    EXPECT_EQ(a->library().get(), b->library().get());
    std::weak_ptr<const PluginLibrary> lib = a->library();
    EXPECT_EQ(lib.use_count(), 2);  // only the instances hold it
    aids[order].reset();
    HeadingAid& survivor = *aids[1 - order];
    const auto out = survivor.on_footfall(some_footfall(), {}, 0.0, 0.01, false, {});
    EXPECT_NEAR(out.heading_rad, (order == 0 ? 2 : 1) * kDeg, 1e-12);
    EXPECT_FALSE(lib.expired());
    aids.clear();
    EXPECT_TRUE(lib.expired());  // unloaded after its last instance
  }
}

TEST(PluginAbi, UnknownKeysAreRejectedWithLineAndPath) {
  const std::string e = load_error<ConfigError>(one_instance("x", "      type: \"null\"\n      optinal: true\n"));
  EXPECT_HAS(e, "mem.yaml:5: aiding.instances.x.optinal: unknown key");
  const std::string p =
      load_error<ConfigError>(one_instance("x", "      type: fixed-offset\n      params:\n        ofset_deg: 3\n"));
  EXPECT_HAS(p, "mem.yaml:6: aiding.instances.x.params.ofset_deg: unknown key");
  const std::string n = load_error<ConfigError>(one_instance("x", "      optional: true\n"));
  EXPECT_HAS(n, "aiding.instances.x: needs a type");
  const std::string y = load_error<ConfigError>(one_instance("x", "      type: null\n"));
  EXPECT_HAS(y, "mem.yaml:4: aiding.instances.x.type: is empty or YAML null; quote");
}

TEST(PluginAbi, WrongTypedParameterNamesFileLineAndKey) {
  const std::string e =
      load_error(one_instance("x", "      type: fixed-offset\n      params:\n        offset_deg: north\n"));
  EXPECT_HAS(e, "heading aid 'x': create failed");
  EXPECT_HAS(e, "mem.yaml:6: aiding.instances.x.params.offset_deg: expected a number, got 'north'");
}

TEST(PluginAbi, PluginPathFromConfigAndEnvironmentIsSearched) {
  auto aids = load("aiding:\n  plugin_path: [" + kFixtures + "]\n  instances:\n    m:\n      type: fixture-misbehaving\n");
  ASSERT_EQ(aids.size(), 1u);
  EXPECT_EQ(aids[0]->type(), "fixture-misbehaving");
  ::setenv("PDRNAV_PLUGIN_PATH", ("/nonexistent:" + kFixtures).c_str(), 1);
  auto env = load(one_instance("m", "      type: fixture-misbehaving\n"));
  ::unsetenv("PDRNAV_PLUGIN_PATH");
  ASSERT_EQ(env.size(), 1u);
}

TEST(PluginAbi, CliListsPluginsAndSaysWhyOthersAreRefused) {
  const std::string cmd = std::string(PDRNAV_CLI) + " plugins --json --path " + kFixtures;
  std::FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  ASSERT_EQ(::pclose(p), 0) << out;
  EXPECT_HAS(out, "\"name\":\"fixed-offset\"");
  EXPECT_HAS(out, "\"name\":\"null\"");
  EXPECT_HAS(out, "\"error\":\"" + kWrongMajor);
  EXPECT_HAS(out, "\"error\":\"no entry point");
}

}  // namespace
}  // namespace pdrnav
