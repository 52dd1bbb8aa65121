// Process isolation of heading-aiding plugins (issue 10): a plugin that segfaults, aborts,
// exits, hangs or prints costs the track no footfall; the run ends with exit 0 and a
// warning naming the instance; a track on stdout stays pure CSV; implausible outputs are
// refused with a reason; a killed run keeps every finished footfall.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <fstream>
#include <limits>
#include <numbers>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "pdrnav/aiding/heading_aid_loader.hpp"
#include "pdrnav/aiding/isolated_heading_aid.hpp"
#include "pdrnav/aiding/plugin_error.hpp"
#include "pdrnav/aiding/plugin_heading_aid.hpp"
#include "pdrnav/aiding/plugin_output_validation.hpp"
#include "pdrnav/common/error.hpp"
#include "scratch_dir_test.hpp"

namespace pdrnav {
namespace {

using testing::ScratchDirTest;

const std::string kFixtures = PDRNAV_FIXTURE_DIR;
const std::string kWalk = std::string(PDRNAV_TEST_DATA_DIR) + "/lord-3dm-gx5-25/SensorConnectData_32.csv.gz";
const std::string kSensor = std::string(PDRNAV_CONFIG_DIR) + "/sensors/lord-3dm-gx5-25.yaml";
const std::string kHostile = kFixtures + "/pdrnav_fixture_hostile.so";
constexpr double kDeg = std::numbers::pi / 180.0;

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << "in: " << (text)

struct Loaded {
  std::vector<std::unique_ptr<HeadingAid>> aids;
  std::vector<std::string> warnings;
  std::vector<std::string> logged;  // "level instance: message"
};

Loaded load(const std::string& instances_yaml) {
  Loaded l;
  const ConfigNode root = ConfigNode::parse("aiding:\n  instances:\n" + instances_yaml, "mem.yaml");
  l.aids = load_heading_aids(
      root.child("aiding"), "",
      [&l](PluginLogLevel level, const std::string& instance, const std::string& m) {
        l.logged.push_back(std::string(to_string(level)) + " " + instance + ": " + m);
      },
      l.warnings);
  return l;
}

std::string hostile(const std::string& name, const std::string& behaviour, const std::string& extra = "") {
  return "    " + name + ":\n      library: " + kHostile + "\n" + extra + "      params: {behaviour: " + behaviour +
         ", at_footfall: 40}\n";
}

Footfall footfall(std::uint64_t index) {
  Footfall f;
  f.index = index;
  f.t = 0.5 * static_cast<double>(index);
  f.heading_rad = 1.0;
  return f;
}

// --- defaults and configuration ---------------------------------------------------------

TEST(PluginIsolation, LibrariesRunIsolatedByDefaultBuiltInsInProcess) {
  auto l = load(hostile("third", "none") + "    builtin:\n      type: fixed-offset\n" +
                "    forced:\n      type: fixed-offset\n      isolation: process\n" +
                hostile("trusted", "none", "      isolation: in-process\n"));
  ASSERT_EQ(l.aids.size(), 4u);
  EXPECT_NE(dynamic_cast<IsolatedHeadingAid*>(l.aids[0].get()), nullptr);
  EXPECT_NE(dynamic_cast<PluginHeadingAid*>(l.aids[1].get()), nullptr);
  EXPECT_NE(dynamic_cast<IsolatedHeadingAid*>(l.aids[2].get()), nullptr);
  EXPECT_NE(dynamic_cast<PluginHeadingAid*>(l.aids[3].get()), nullptr);
  EXPECT_EQ(l.aids[0]->type(), "fixture-hostile");  // the child's descriptor name
  EXPECT_EQ(l.aids[2]->type(), "fixed-offset");
  // The isolated fixed-offset answers exactly as the in-process one.
  const std::vector<NavigatedSample> samples(5);
  l.aids[1]->seed(90 * kDeg, 0.01);
  l.aids[2]->seed(90 * kDeg, 0.01);
  const auto a = l.aids[1]->on_footfall(footfall(3), samples, 1.0, 0.01, false, {});
  const auto b = l.aids[2]->on_footfall(footfall(3), samples, 1.0, 0.01, false, {});
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.heading_rad, b.heading_rad);
  EXPECT_EQ(a.variance_rad2, b.variance_rad2);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.values, b.values);
}

double value_of(const HeadingOutput& o, const std::string& name) {
  for (const auto& [n, v] : o.values)
    if (n == name) return v;
  return -999.0;
}

TEST(PluginIsolation, AnAidHearsWhatTheAidsBeforeItSaidInProcessAndIsolated) {
  // The aid_output service (ABI 1.5): each instance is handed the outputs of those before it
  // at this footfall, in the order of aiding.instances; in a child process as in-process.
  auto l = load("    first:\n      type: fixed-offset\n      params: {offset_deg: 3, heard: second}\n"
                "    second:\n      type: fixed-offset\n      params: {offset_deg: 5, heard: first}\n"
                "    third:\n      type: fixed-offset\n      isolation: process\n      params: {offset_deg: 7, heard: second}\n"
                "    fourth:\n      type: fixed-offset\n      isolation: process\n      params: {offset_deg: 9, heard: none}\n");
  ASSERT_EQ(l.aids.size(), 4u);
  ASSERT_NE(dynamic_cast<IsolatedHeadingAid*>(l.aids[2].get()), nullptr);
  std::vector<HeadingOutput> out(4);
  std::vector<AidReport> reports(4);
  for (std::size_t i = 0; i < 4; ++i) {
    out[i] = l.aids[i]->on_footfall(footfall(3), {}, 1.0, 0.01, false, std::span<const AidReport>(reports.data(), i));
    reports[i] = {&l.aids[i]->instance_name(), &l.aids[i]->type(), true, &out[i]};
  }
  EXPECT_TRUE(std::isnan(value_of(out[0], "heard_offset_deg")));  // second speaks after it
  EXPECT_EQ(value_of(out[1], "heard_offset_deg"), 3.0);
  EXPECT_EQ(value_of(out[2], "heard_offset_deg"), 5.0);           // across the process boundary
  EXPECT_TRUE(std::isnan(value_of(out[3], "heard_offset_deg")));  // no such instance
  // Outside on_footfall nothing is heard: the next footfall starts afresh.
  const auto again = l.aids[1]->on_footfall(footfall(4), {}, 1.0, 0.01, false, {});
  EXPECT_TRUE(std::isnan(value_of(again, "heard_offset_deg")));
}

TEST(PluginIsolation, IsolationAndTimeoutAreValidated) {
  auto error = [](const std::string& yaml) {
    try {
      load(yaml);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_HAS(error("    x:\n      type: \"null\"\n      isolation: sandbox\n"),
             "aiding.instances.x.isolation: 'sandbox' is not one of: process, in-process");
  EXPECT_HAS(error("    x:\n      type: \"null\"\n      timeout_ms: 100\n"),
             "aiding.instances.x.timeout_ms: is the watchdog of an isolated instance");
  EXPECT_HAS(error(hostile("x", "none", "      timeout_ms: 0\n")), "aiding.instances.x.timeout_ms");
  // Unknown params are still caught, now by the child.
  EXPECT_HAS(error("    x:\n      library: " + kHostile + "\n      params: {behavior: loop}\n"),
             "mem.yaml:5: aiding.instances.x.params.behavior: unknown key");
}

TEST(PluginIsolation, CreateFailureInTheChildIsTheSameError) {
  try {
    load(hostile("bad", "nonsense"));
    FAIL() << "an unknown behaviour was accepted";
  } catch (const PluginError& e) {
    EXPECT_EQ(e.instance(), "bad");
    EXPECT_HAS(std::string(e.what()), "mem.yaml:4: heading aid 'bad': create failed (" + kHostile + "): unknown behaviour");
  }
}

// --- the watchdog ---------------------------------------------------------------------

struct Case {
  const char* behaviour;
  const char* reason;
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.behaviour; }

class HostileInstance : public ::testing::TestWithParam<Case> {};

TEST_P(HostileInstance, IsDisabledWithAReasonAndTheCallerGoesOn) {
  auto l = load(hostile("evil", GetParam().behaviour, "      timeout_ms: 1500\n"));  // room for a loaded machine
  ASSERT_EQ(l.aids.size(), 1u);
  auto* iso = dynamic_cast<IsolatedHeadingAid*>(l.aids[0].get());
  ASSERT_NE(iso, nullptr);
  HeadingAid& aid = *l.aids[0];
  aid.set_active(true);
  EXPECT_EQ(aid.on_footfall(footfall(39), {}, 0.0, 0.01, false, {}).kind, HeadingOutput::Kind::heading_correction);
  const auto out = aid.on_footfall(footfall(40), {}, 0.0, 0.01, false, {});
  EXPECT_EQ(out.kind, HeadingOutput::Kind::none);
  const std::string why = aid.disabled_reason();
  EXPECT_HAS(why, GetParam().reason);
  EXPECT_HAS(why, "at footfall 40 (t = 20 s)");
  EXPECT_EQ(out.status, "disabled: " + why);
  EXPECT_EQ(iso->child_pid(), -1);  // reaped: no zombie, no orphan
  ASSERT_EQ(l.logged.size(), 1u);
  EXPECT_HAS(l.logged[0], "warning evil: disabled: " + why + "; the run goes on without it");
  // From now on it says nothing, at once, and seed/set_active are no-ops.
  aid.seed(0.0, 0.01);
  aid.set_active(false);
  EXPECT_EQ(aid.on_footfall(footfall(41), {}, 0.0, 0.01, false, {}).kind, HeadingOutput::Kind::none);
  EXPECT_EQ(l.logged.size(), 1u);
}

INSTANTIATE_TEST_SUITE_P(Behaviours, HostileInstance,
                         ::testing::Values(Case{"segfault", "crashed (Segmentation fault)"},
                                           Case{"abort", "crashed (Aborted)"}, Case{"exit", "exited with status 0"},
                                           Case{"sigkill", "crashed (Killed)"},
                                           Case{"loop", "hung (no answer within 1500 ms; killed)"}),
                         [](const auto& info) { return std::string(info.param.behaviour); });

TEST(PluginIsolation, ContractErrorsStayErrorsAndTheChildLives) {
  auto l = load("    wild:\n      library: " + kFixtures + "/pdrnav_fixture_misbehaving.so\n      params: {mode: throw}\n");
  auto* iso = dynamic_cast<IsolatedHeadingAid*>(l.aids.at(0).get());
  ASSERT_NE(iso, nullptr);
  for (int i = 0; i < 2; ++i) {
    try {
      iso->on_footfall(footfall(3), {}, 0.0, 0.01, false, {});
      FAIL() << "a throwing on_footfall passed";
    } catch (const PluginError& e) {
      EXPECT_EQ(e.instance(), "wild");
      EXPECT_HAS(std::string(e.what()), "on_footfall failed at footfall 3 (t = 1.5 s): on_footfall: on_footfall failed on purpose");
    }
  }
  EXPECT_TRUE(iso->disabled_reason().empty());
  EXPECT_GT(iso->child_pid(), 0);
}

// --- plausibility ---------------------------------------------------------------------

pdrnav_heading_output correction(double variance) {
  pdrnav_heading_output o{};
  o.struct_size = sizeof o;
  o.kind = PDRNAV_OUTPUT_HEADING_CORRECTION;
  o.heading_rad = 0.1;
  o.variance_rad2 = variance;
  return o;
}

TEST(PluginOutputValidation, ImplausibleVariancesAreRefusedWithAReason) {
  const auto huge = validate_plugin_output(correction(1e300), "at footfall 7 (t = 3 s)");
  EXPECT_EQ(huge.kind, HeadingOutput::Kind::none);
  EXPECT_HAS(huge.refused, "variance 1e+300 rad^2 (sigma 5.72958e+151 deg) above the plausible 180 deg");
  EXPECT_HAS(huge.refused, "at footfall 7 (t = 3 s)");
  EXPECT_EQ(huge.status, "refused: " + huge.refused);
  EXPECT_EQ(validate_plugin_output(correction(std::numbers::pi * std::numbers::pi * 1.01), "").kind,
            HeadingOutput::Kind::none);
  const auto tiny = validate_plugin_output(correction(1e-20), "");
  EXPECT_EQ(tiny.kind, HeadingOutput::Kind::none);
  EXPECT_HAS(tiny.refused, "below the plausible 0.01 deg");
  const auto fine = validate_plugin_output(correction(4 * kDeg * kDeg), "");
  EXPECT_EQ(fine.kind, HeadingOutput::Kind::heading_correction);
  EXPECT_TRUE(fine.refused.empty());
  EXPECT_EQ(validate_plugin_output(correction(std::pow(179 * kDeg, 2)), "").kind, HeadingOutput::Kind::heading_correction);
}

TEST(PluginOutputValidation, BrokenContractsThrowAndStringsAreBounded) {
  EXPECT_THROW(validate_plugin_output(correction(std::numeric_limits<double>::infinity()), ""), PluginError);
  EXPECT_THROW(validate_plugin_output(correction(-1.0), ""), PluginError);
  auto o = correction(0.01);
  o.heading_rad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(validate_plugin_output(o, ""), PluginError);
  o = correction(0.01);
  o.kind = 7;
  try {
    validate_plugin_output(o, "at footfall 1 (t = 0 s)");
    FAIL();
  } catch (const PluginError& e) {
    EXPECT_TRUE(e.instance().empty());
    EXPECT_EQ(e.message(), "on_footfall returned unknown output kind 7 at footfall 1 (t = 0 s)");
  }
  o = correction(0.01);
  o.value_count = PDRNAV_MAX_VALUES + 1;
  EXPECT_THROW(validate_plugin_output(o, ""), PluginError);
  // No NUL anywhere: cut at the array, never read past it; control characters become spaces.
  o = correction(0.01);
  o.value_count = PDRNAV_MAX_VALUES;
  std::memset(o.status, 'x', sizeof o.status);
  o.status[3] = '\n';
  for (auto& v : o.values) std::memset(v.name, 'n', sizeof v.name);
  const auto r = validate_plugin_output(o, "");
  EXPECT_EQ(r.status.size(), sizeof o.status);
  EXPECT_EQ(r.status[3], ' ');
  ASSERT_EQ(r.values.size(), static_cast<std::size_t>(PDRNAV_MAX_VALUES));
  EXPECT_EQ(r.values[0].first.size(), sizeof o.values[0].name);
}

// --- the CLI on a real walk -----------------------------------------------------------

struct CliResult {
  int status = -1;     // exit code, -1 when killed by a signal
  int signal = 0;
  std::string out;     // stdout
  std::string err;     // stderr
};

class IsolationCli : public ScratchDirTest {
 protected:
  // `pdrnav run` on walk 32 with these aiding instances ("" for none).
  CliResult run(const std::string& instances, const std::string& output, const std::string& extra = "") {
    std::string config = "version: 1\n";
    if (!instances.empty()) config += "aiding:\n  instances:\n" + instances;
    const std::string cfg = write("run.yaml", config);
    const std::string err = (dir_ / "stderr.txt").string();
    const std::string cmd = std::string("'") + PDRNAV_CLI + "' run --no-progress --config '" + cfg + "' --input '" + kWalk +
                            "' --sensor '" + kSensor + "' --output '" + output + "' " + extra + " 2>'" + err + "'";
    CliResult r;
    FILE* p = ::popen(cmd.c_str(), "r");
    if (!p) return r;
    std::array<char, 4096> buf{};
    for (std::size_t n; (n = std::fread(buf.data(), 1, buf.size(), p)) > 0;) r.out.append(buf.data(), n);
    const int st = ::pclose(p);
    // popen runs a shell: a pdrnav killed by signal S shows as exit code 128 + S.
    if (WIFSIGNALED(st)) {
      r.signal = WTERMSIG(st);
    } else if (WIFEXITED(st) && WEXITSTATUS(st) > 128) {
      r.signal = WEXITSTATUS(st) - 128;
    } else if (WIFEXITED(st)) {
      r.status = WEXITSTATUS(st);
    }
    std::ifstream e(err);
    std::stringstream ss;
    ss << e.rdbuf();
    r.err = ss.str();
    return r;
  }
  static std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> v;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) v.push_back(l);
    return v;
  }
  std::vector<std::string> file_lines(const std::string& name) const {
    std::ifstream in(dir_ / name);
    std::stringstream ss;
    ss << in.rdbuf();
    return lines(ss.str());
  }
  // Rows of the PDR-only track (header included), computed once.
  std::size_t baseline_lines() {
    static std::size_t n = 0;
    if (n == 0) {
      const CliResult r = run("", (dir_ / "plain.csv").string());
      EXPECT_EQ(r.status, 0) << r.err;
      n = file_lines("plain.csv").size();
    }
    return n;
  }
  // Every line a track row: the header, then 17 fields each, numbers where numbers go.
  static void expect_pure_csv(const std::vector<std::string>& ls) {
    ASSERT_FALSE(ls.empty());
    EXPECT_EQ(ls[0].rfind("t,x,y,z,heading_deg", 0), 0u) << ls[0];
    for (std::size_t i = 1; i < ls.size(); ++i) {
      EXPECT_EQ(std::count(ls[i].begin(), ls[i].end(), ','), std::count(ls[0].begin(), ls[0].end(), ',')) << "line " << i << ": " << ls[i];
      char* end = nullptr;
      std::strtod(ls[i].c_str(), &end);
      EXPECT_EQ(*end, ',') << "line " << i << ": " << ls[i];
    }
  }
};

class HostileRun : public IsolationCli, public ::testing::WithParamInterface<Case> {};

TEST_P(HostileRun, LosesNoFootfallAndWarnsNamingTheInstance) {
  const std::size_t expected = baseline_lines();
  ASSERT_GT(expected, 50u);
  // 2 s: a watchdog of 500 ms fired once on a healthy answer with the 2 cores loaded 4 deep.
  const std::string instances = hostile("evil", GetParam().behaviour, "      timeout_ms: 2000\n") +
                                "    good:\n      type: fixed-offset\n      params: {offset_deg: 0, sigma_deg: 3}\n";
  const CliResult r = run(instances, (dir_ / "track.csv").string());
  EXPECT_EQ(r.status, 0) << r.err;
  const auto track = file_lines("track.csv");
  EXPECT_EQ(track.size(), expected) << r.err;
  EXPECT_HAS(r.out, "warning    heading aid 'evil': disabled: " + std::string(GetParam().reason));
  EXPECT_HAS(r.err, "evil: disabled: ");  // said when it happened, too
  // The good instance takes over from the footfall the evil one died at.
  ASSERT_GT(track.size(), 45u);
  EXPECT_HAS(track[40], ",evil,");
  EXPECT_HAS(track[42], ",good,");
}

INSTANTIATE_TEST_SUITE_P(Behaviours, HostileRun,
                         ::testing::Values(Case{"segfault", "crashed (Segmentation fault) at footfall 40"},
                                           Case{"abort", "crashed (Aborted) at footfall 40"},
                                           Case{"exit", "exited with status 0 at footfall 40"},
                                           Case{"loop", "hung (no answer within 2000 ms; killed) at footfall 40"}),
                         [](const auto& info) { return std::string(info.param.behaviour); });

TEST_F(IsolationCli, APrintingPluginNeverReachesAStdoutTrackIsolatedOrInProcess) {
  const std::size_t expected = baseline_lines();
  for (const char* isolation : {"process", "in-process"}) {
    const CliResult r = run(hostile("loud", "print", std::string("      isolation: ") + isolation + "\n"), "-");
    EXPECT_EQ(r.status, 0) << r.err;
    const auto ls = lines(r.out);
    EXPECT_EQ(ls.size(), expected) << isolation;
    expect_pure_csv(ls);
    EXPECT_HAS(r.err, "hostile: printf at footfall 40");
    EXPECT_HAS(r.err, "hostile: write(1) junk");
  }
}

TEST_F(IsolationCli, AHugeVarianceIsRefusedCountedAndWarned) {
  const std::size_t expected = baseline_lines();
  const CliResult r = run(hostile("wide", "huge-variance"), (dir_ / "track.csv").string(), "--json");
  EXPECT_EQ(r.status, 0) << r.err;
  const auto track = file_lines("track.csv");
  ASSERT_EQ(track.size(), expected);
  for (std::size_t i = 1; i < track.size(); ++i) {
    std::vector<std::string> f;
    std::stringstream row(track[i]);
    for (std::string x; std::getline(row, x, ',');) f.push_back(x);
    ASSERT_GT(f.size(), 13u);
    EXPECT_LT(std::stod(f[12]), 180.0) << "sigma_heading_deg at row " << i;
  }
  EXPECT_HAS(r.out, "heading aid 'wide': " + std::to_string(expected - 1 - 40) + " outputs refused as implausible");
  EXPECT_HAS(r.out, "variance 1e+300 rad^2 (sigma 5.72958e+151 deg) above the plausible 180 deg");
}

// A broken contract (a NaN heading) is an error of that instance, not of the run: it is taken
// out, in-process or isolated, and the track goes on to the end (before: exit 1 mid-walk).
TEST_F(IsolationCli, AnInstanceThatBreaksTheContractIsDisabledAndTheRunGoesOn) {
  const std::size_t expected = baseline_lines();
  for (const char* isolation : {"in-process", "process"}) {
    const std::string instances = "    wild:\n      library: " + kFixtures + "/pdrnav_fixture_misbehaving.so\n      isolation: " +
                                  isolation + "\n      params: {mode: nan}\n";
    const CliResult r = run(instances, (dir_ / "track.csv").string());
    EXPECT_EQ(r.status, 0) << isolation << ": " << r.err;
    EXPECT_EQ(file_lines("track.csv").size(), expected) << isolation;
    EXPECT_HAS(r.out, "warning    heading aid 'wild': disabled: (fixture-misbehaving) on_footfall returned a non-finite "
                      "heading (nan) at footfall 0");
  }
}

TEST_F(IsolationCli, AKilledRunKeepsEveryFinishedFootfall) {
  // In-process on purpose: the plugin kills pdrnav itself at footfall 40, mid-footfall.
  for (const char* durable : {"", "--durable"}) {
    const CliResult r = run(hostile("killer", "sigkill", "      isolation: in-process\n"), (dir_ / "track.csv").string(), durable);
    EXPECT_EQ(r.signal, SIGKILL) << r.err;
    const auto track = file_lines("track.csv");
    EXPECT_EQ(track.size(), 1u + 40u) << "header and footfalls 0..39";  // only footfall 40 lost
  }
}

}  // namespace
}  // namespace pdrnav
