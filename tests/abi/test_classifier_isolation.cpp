// Process isolation of context classifiers (ABI 1.3), as for heading aids: a classifier that
// segfaults, aborts, exits or hangs is disabled with a warning naming it and the run goes on
// with every footfall (exit 0); a well-behaved isolated classifier proposes exactly what it
// proposes in-process; its printing goes to stderr, never into a track on stdout; the loader
// isolates a library by default and keeps the built-in "environment" in-process.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "pdrnav/aiding/heading_aid_loader.hpp"
#include "pdrnav/aiding/heading_fusion.hpp"
#include "pdrnav/aiding/isolated_context_classifier.hpp"
#include "pdrnav/aiding/plugin_context_classifier.hpp"
#include "pdrnav/aiding/plugin_error.hpp"
#include "pdrnav/common/error.hpp"
#include "scratch_dir_test.hpp"

namespace pdrnav {
namespace {

using testing::ScratchDirTest;

const std::string kFixtures = PDRNAV_FIXTURE_DIR;
const std::string kHostile = kFixtures + "/pdrnav_fixture_hostile_classifier.so";
const std::string kWalk = std::string(PDRNAV_TEST_DATA_DIR) + "/lord-3dm-gx5-25/SensorConnectData_32.csv.gz";
const std::string kSensor = std::string(PDRNAV_CONFIG_DIR) + "/sensors/lord-3dm-gx5-25.yaml";

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << "in: " << (text)

struct Loaded {
  std::unique_ptr<ContextClassifier> classifier;
  std::vector<std::string> warnings;
  std::vector<std::string> logged;  // "level instance: message"
};

// `definition`: the lines of contexts.classifier, indented by four.
Loaded load(const std::string& definition) {
  Loaded l;
  const ConfigNode root = ConfigNode::parse("contexts:\n  classifier:\n" + definition, "mem.yaml");
  l.classifier = load_context_classifier(
      root.child("contexts").child("classifier"), root.find_child("aiding"), "",
      [&l](PluginLogLevel level, const std::string& instance, const std::string& m) {
        l.logged.push_back(std::string(to_string(level)) + " " + instance + ": " + m);
      },
      l.warnings);
  return l;
}

std::string hostile(const std::string& mode, const std::string& extra = "", int at_footfall = 5) {
  return "    library: " + kHostile + "\n" + extra + "    params: {mode: " + mode +
         ", at_footfall: " + std::to_string(at_footfall) + "}\n";
}

// A few strides' worth of input, every field the request carries set to something.
struct Inputs {
  std::string mag = "mag", mag_type = "magnetometer", hde = "hde", hde_type = "hde";
  HeadingOutput mag_out, hde_out;
  std::vector<NavigatedSample> samples;
  std::vector<AidReport> reports;

  Inputs() {
    mag_out.kind = HeadingOutput::Kind::absolute_heading;
    mag_out.heading_rad = 1.25;
    mag_out.variance_rad2 = 0.002;
    mag_out.flags = 3;
    mag_out.status = "clean, calibrated";
    mag_out.values = {{"field_error_pct", 0.4}, {"dip_error_deg", -0.3}};
    hde_out.status = "waiting for a corridor";
    reports = {{&mag, &mag_type, true, &mag_out}, {&hde, &hde_type, false, &hde_out}};
  }
  Footfall footfall(std::uint64_t i) {
    Footfall f;
    f.index = i;
    f.t = 1.5 + static_cast<double>(i);
    f.heading_rad = 0.1 * static_cast<double>(i);
    f.position = Eigen::Vector3d(0.3 * static_cast<double>(i), 1.4 * static_cast<double>(i), 0.0);
    f.step = Eigen::Vector3d(0.0, 1.4, 0.0);
    f.mean_mag = Eigen::Vector3d(20.0, 5.0, -40.0 - static_cast<double>(i));
    samples.assign(3 + i % 4, NavigatedSample{});
    for (std::size_t k = 0; k < samples.size(); ++k) {
      NavigatedSample& s = samples[k];
      s.raw.t = f.t - 0.01 * static_cast<double>(samples.size() - k);
      s.raw.gyro = Eigen::Vector3d(0.01, -0.02, 0.1 * static_cast<double>(k));
      s.raw.accel = Eigen::Vector3d(0.2 * static_cast<double>(k), 0.0, 9.81);
      s.raw.mag = Eigen::Vector3d(20.0, 5.0 + static_cast<double>(k), -40.0);
      s.raw.has_mag = true;
      s.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * static_cast<double>(k + i), Eigen::Vector3d::UnitZ()));
      s.stance = k % 2 == 0;
    }
    return f;
  }
  ClassifierContext context(std::uint64_t i) const {
    return {i < 4 ? "outdoor" : "indoor", i % 3 != 0, 0.7 + 0.01 * static_cast<double>(i), 0.004, i > 2};
  }
  ContextProposal classify(ContextClassifier& c, std::uint64_t i) {
    const Footfall f = footfall(i);
    return c.classify(f, samples, reports, context(i));
  }
};

// --- defaults and configuration ---------------------------------------------------------

TEST(ClassifierIsolation, ALibraryRunsIsolatedByDefaultTheBuiltInInProcess) {
  auto third = load(hostile("ok"));
  EXPECT_NE(dynamic_cast<IsolatedContextClassifier*>(third.classifier.get()), nullptr);
  EXPECT_EQ(third.classifier->type(), "fixture-hostile-classifier");  // the child's descriptor name
  EXPECT_EQ(third.classifier->instance_name(), "classifier");
  auto builtin = load("    type: environment\n");
  EXPECT_NE(dynamic_cast<PluginContextClassifier*>(builtin.classifier.get()), nullptr);
  auto forced = load("    type: environment\n    isolation: process\n    timeout_ms: 1000\n");
  EXPECT_NE(dynamic_cast<IsolatedContextClassifier*>(forced.classifier.get()), nullptr);
  EXPECT_EQ(forced.classifier->type(), "environment");
  auto trusted = load(hostile("ok", "    isolation: in-process\n"));
  EXPECT_NE(dynamic_cast<PluginContextClassifier*>(trusted.classifier.get()), nullptr);
  for (const Loaded* l : {&third, &builtin, &forced, &trusted}) {
    EXPECT_TRUE(l->warnings.empty());
    EXPECT_TRUE(l->classifier->disabled_reason().empty());
  }
}

// What loading `definition` threw as an E; "" when it loaded.
template <class E>
std::string thrown(const std::string& definition) {
  try {
    load(definition);
    return "";
  } catch (const E& e) {
    return e.what();
  }
}

TEST(ClassifierIsolation, IsolationAndTimeoutAreValidated) {
  const auto error = thrown<ConfigError>;
  EXPECT_HAS(error("    type: environment\n    isolation: sandbox\n"),
             "mem.yaml:4: contexts.classifier.isolation: 'sandbox' is not one of: process, in-process");
  EXPECT_HAS(error("    type: environment\n    timeout_ms: 100\n"),
             "contexts.classifier.timeout_ms: is the watchdog of an isolated instance; this one runs in-process "
             "(isolation: in-process, the default for a built-in)");
  EXPECT_HAS(error(hostile("ok", "    timeout_ms: 0\n")), "contexts.classifier.timeout_ms");
  // Unknown params are still caught, now by the child.
  EXPECT_HAS(error("    library: " + kHostile + "\n    params: {mood: ok}\n"),
             "mem.yaml:4: contexts.classifier.params.mood: unknown key");
}

TEST(ClassifierIsolation, CreateFailureInTheChildIsTheSameError) {
  const std::string messages[2] = {thrown<PluginError>(hostile("nonsense", "    isolation: process\n")),
                                   thrown<PluginError>(hostile("nonsense", "    isolation: in-process\n"))};
  EXPECT_HAS(messages[0], "mem.yaml:3: context classifier 'classifier': create failed (" + kHostile + "): unknown mode");
  EXPECT_EQ(messages[0], messages[1]);
  // Optional: a warning, and no classifier.
  auto l = load(hostile("nonsense", "    optional: true\n"));
  EXPECT_FALSE(l.classifier);
  ASSERT_EQ(l.warnings.size(), 1u);
  EXPECT_HAS(l.warnings[0], "create failed");
  EXPECT_HAS(l.warnings[0], "optional instance: going on without it");
}

// --- the same answers -------------------------------------------------------------------

void expect_same(const ContextProposal& a, const ContextProposal& b, std::uint64_t i) {
  EXPECT_EQ(a.context, b.context) << "footfall " << i;
  EXPECT_EQ(a.confidence, b.confidence) << "footfall " << i;
  EXPECT_EQ(a.status, b.status) << "footfall " << i;
  ASSERT_EQ(a.values.size(), b.values.size()) << "footfall " << i;
  for (std::size_t k = 0; k < a.values.size(); ++k) {
    EXPECT_EQ(a.values[k].first, b.values[k].first) << "footfall " << i;
    // Bit for bit: NaN ("not available") included.
    EXPECT_EQ(std::memcmp(&a.values[k].second, &b.values[k].second, sizeof(double)), 0)
        << "footfall " << i << ": " << a.values[k].first << " " << a.values[k].second << " vs " << b.values[k].second;
  }
}

TEST(ClassifierIsolation, AWellBehavedIsolatedClassifierProposesExactlyAsInProcess) {
  auto isolated = load(hostile("ok"));
  auto in_process = load(hostile("ok", "    isolation: in-process\n"));
  ASSERT_NE(dynamic_cast<IsolatedContextClassifier*>(isolated.classifier.get()), nullptr);
  Inputs in;
  for (std::uint64_t i = 0; i < 12; ++i) {
    const ContextProposal a = in.classify(*in_process.classifier, i);
    const ContextProposal b = in.classify(*isolated.classifier, i);
    expect_same(a, b, i);
    // ... and the request carried everything: the digest is of these inputs.
    EXPECT_EQ(b.context, i >= 2 ? "indoor" : "");
    ASSERT_EQ(b.values.size(), 13u);
    EXPECT_EQ(b.values[0], std::make_pair(std::string("index"), static_cast<double>(i)));
    EXPECT_EQ(b.values[5].second, static_cast<double>(in.samples.size()));
    EXPECT_EQ(b.values[9].second, 2.0);   // reports
    EXPECT_EQ(b.values[12].second, 0.4);  // the first report's first value
    EXPECT_EQ(b.status, std::string("in ") + (i < 4 ? "outdoor" : "indoor") + (i % 3 ? " (auto)" : " (commanded)") +
                            " 2 reports; first mag (magnetometer) says 'clean, calibrated'");
  }
  EXPECT_TRUE(isolated.logged.empty());
}

TEST(ClassifierIsolation, TheBuiltInProposesExactlyAsInProcessWhenIsolated) {
  auto isolated = load("    type: environment\n    isolation: process\n");
  auto in_process = load("    type: environment\n");
  Inputs in;
  in.mag_out.values = {{"field_error_pct", 0.2}, {"dip_error_deg", -0.1}};
  in.mag_out.flags = 0;  // calibrated, clean
  std::vector<std::string> proposed;
  for (std::uint64_t i = 0; i < 40; ++i) {
    if (i == 20) in.mag_out.values = {{"field_error_pct", 12.0}, {"dip_error_deg", 6.0}};
    const ContextProposal a = in.classify(*in_process.classifier, i);
    expect_same(a, in.classify(*isolated.classifier, i), i);
    if (proposed.empty() || proposed.back() != a.context) proposed.push_back(a.context);
  }
  // It did change its mind on the way (outdoor on the clean field, then the disturbed one).
  EXPECT_GE(proposed.size(), 3u) << ::testing::PrintToString(proposed);
}

TEST(ClassifierIsolation, AReportedErrorIsAPluginErrorAndTheChildLives) {
  auto isolated = load(hostile("error", "", 2));
  auto in_process = load(hostile("error", "    isolation: in-process\n", 2));
  auto* iso = dynamic_cast<IsolatedContextClassifier*>(isolated.classifier.get());
  ASSERT_NE(iso, nullptr);
  Inputs in;
  std::string messages[2];
  Loaded* loaded[2] = {&in_process, &isolated};
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(in.classify(*loaded[k]->classifier, 1).context, "");
    try {
      in.classify(*loaded[k]->classifier, 2);
      ADD_FAILURE() << "a failing classify passed";
    } catch (const PluginError& e) {
      EXPECT_EQ(e.instance(), "classifier");
      messages[k] = e.what();
    }
  }
  EXPECT_EQ(messages[0],
            "context classifier 'classifier': (fixture-hostile-classifier) classify failed at footfall 2 (t = 3.5 s): "
            "classify failed on purpose");
  EXPECT_EQ(messages[1], messages[0]);
  EXPECT_TRUE(iso->disabled_reason().empty());
  EXPECT_GT(iso->child_pid(), 0);
}

// --- the watchdog ---------------------------------------------------------------------

struct Case {
  const char* mode;
  const char* reason;
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.mode; }

const auto kCases = ::testing::Values(Case{"segfault", "crashed (Segmentation fault)"}, Case{"abort", "crashed (Aborted)"},
                                      Case{"exit", "exited with status 0"},
                                      Case{"hang", "hung (no answer within 1500 ms; killed)"});
const auto kCaseName = [](const auto& info) { return std::string(info.param.mode); };

class HostileClassifier : public ::testing::TestWithParam<Case> {};

TEST_P(HostileClassifier, IsDisabledWithAWarningNamingItAndProposesNothing) {
  auto l = load(hostile(GetParam().mode, "    timeout_ms: 1500\n"));
  auto* iso = dynamic_cast<IsolatedContextClassifier*>(l.classifier.get());
  ASSERT_NE(iso, nullptr);
  Inputs in;
  for (std::uint64_t i = 0; i < 5; ++i) EXPECT_EQ(in.classify(*iso, i).context, i >= 2 ? "indoor" : "");
  const ContextProposal p = in.classify(*iso, 5);
  EXPECT_EQ(p.context, "");
  EXPECT_EQ(p.confidence, 0.0);
  const std::string why = iso->disabled_reason();
  EXPECT_HAS(why, GetParam().reason);
  EXPECT_HAS(why, "at footfall 5 (t = 6.5 s)");
  EXPECT_EQ(p.status, "disabled: " + why);
  EXPECT_EQ(iso->child_pid(), -1);  // reaped: no zombie, no orphan
  ASSERT_EQ(l.logged.size(), 1u);
  EXPECT_EQ(l.logged[0], "warning classifier: disabled: " + why + "; the context changes only on command from then on");
  // From now on it says nothing, at once, and warns no more.
  const ContextProposal later = in.classify(*iso, 6);
  EXPECT_EQ(later.context, "");
  EXPECT_EQ(later.status, p.status);
  EXPECT_EQ(l.logged.size(), 1u);
}

INSTANTIATE_TEST_SUITE_P(Modes, HostileClassifier, kCases, kCaseName);

class HostileClassifierInTheFusion : public ::testing::TestWithParam<Case> {};

TEST_P(HostileClassifierInTheFusion, IsTakenOutOfTheRunAndEveryFootfallIsFused) {
  auto l = load(hostile(GetParam().mode, "    timeout_ms: 1500\n", 8));
  // One in-process fixed-offset aid, active indoors only.
  const ConfigNode aiding = ConfigNode::parse("instances:\n  b:\n    type: fixed-offset\n", "aids.yaml");
  std::vector<std::string> warnings;
  ContextConfig cc;
  cc.initial = "outdoor";
  cc.active = {{"outdoor", {}}, {"indoor", {"b"}}};
  cc.hysteresis_s = 2.0;
  cc.min_dwell_s = 0.0;
  HeadingFusion fusion(load_heading_aids(aiding, "", {}, warnings), ContextManager(cc), std::move(l.classifier));
  Inputs in;
  int fused = 0;
  for (std::uint64_t i = 0; i < 14; ++i) {
    const Footfall f = in.footfall(i);
    const FusedHeading& h = fusion.on_footfall(f, in.samples);
    ++fused;
    if (i < 8) {
      EXPECT_TRUE(fusion.classifier_disabled_reason().empty()) << i;
    } else {
      EXPECT_EQ(h.context, "indoor") << "the context stays where the classifier left it";
    }
  }
  EXPECT_EQ(fused, 14);
  const std::string why = fusion.classifier_disabled_reason();
  EXPECT_HAS(why, GetParam().reason);
  EXPECT_HAS(why, "at footfall 8 (t = 9.5 s)");
  EXPECT_EQ(fusion.last_proposal().status, "disabled: " + why);
  EXPECT_EQ(fusion.current().source, "b");
  ASSERT_EQ(l.logged.size(), 1u);
  EXPECT_HAS(l.logged[0], "warning classifier: disabled: " + why);
}

INSTANTIATE_TEST_SUITE_P(Modes, HostileClassifierInTheFusion, kCases, kCaseName);

// --- the CLI on a real walk -----------------------------------------------------------

class ClassifierIsolationCli : public ScratchDirTest {
 protected:
  // `pdrnav run` on walk 32 with a fixed-offset aid active indoors and this classifier
  // definition ("" for none).
  testing::CliRun run(const std::string& classifier, const std::string& output, const std::string& extra = "",
                      const std::string& stderr_file = "") {
    std::string config =
        "version: 1\naiding:\n  instances:\n    good:\n      type: fixed-offset\n      params: {offset_deg: 0, "
        "sigma_deg: 3}\ncontexts:\n  initial: outdoor\n  hysteresis_s: 2\n  min_dwell_s: 0\n  active:\n    outdoor: []\n"
        "    indoor: [good]\n";
    if (!classifier.empty()) config += "  classifier:\n" + classifier;
    const std::string cfg = write("run.yaml", config);
    return testing::run_cli("run --no-progress --config '" + cfg + "' --input '" + kWalk + "' --sensor '" + kSensor +
                                "' --output '" + output + "' " + extra,
                            stderr_file);
  }
  std::vector<std::string> file_lines(const std::string& name) const {
    std::ifstream in(dir_ / name);
    std::vector<std::string> v;
    for (std::string l; std::getline(in, l);) v.push_back(l);
    return v;
  }
  static std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> v;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) v.push_back(l);
    return v;
  }
  // Rows of the track without a classifier (header included), computed once.
  std::size_t baseline_lines() {
    static std::size_t n = 0;
    if (n == 0) {
      const testing::CliRun r = run("", (dir_ / "plain.csv").string());
      EXPECT_EQ(r.status, 0) << r.output;
      n = file_lines("plain.csv").size();
    }
    return n;
  }
};

class HostileClassifierRun : public ClassifierIsolationCli, public ::testing::WithParamInterface<Case> {};

TEST_P(HostileClassifierRun, LosesNoFootfallAndWarnsNamingTheClassifier) {
  const std::size_t expected = baseline_lines();
  ASSERT_GT(expected, 50u);
  // Watchdogs with room for a loaded machine (500 ms once fired on a healthy answer, 2 cores
  // loaded 4 deep).
  const std::string reason = std::string(GetParam().reason) == "hung (no answer within 1500 ms; killed)"
                                 ? "hung (no answer within 2000 ms; killed)"
                                 : GetParam().reason;
  const testing::CliRun r =
      run(hostile(GetParam().mode, "    timeout_ms: 2000\n", 20), (dir_ / "track.csv").string());
  EXPECT_EQ(r.status, 0) << r.output;
  const auto track = file_lines("track.csv");
  EXPECT_EQ(track.size(), expected) << r.output;
  // Said when it happened (the plugin log line) and in the summary.
  EXPECT_HAS(r.output, "classifier: disabled: " + reason + " at footfall 20 (t = ");
  EXPECT_HAS(r.output, "context classifier 'classifier': disabled: " + reason + " at footfall 20 (t = ");
  // It had switched to indoor (the fixed-offset aid steering) before it died; the context stays.
  ASSERT_GT(track.size(), 40u);
  EXPECT_HAS(track[19], ",indoor,");
  EXPECT_HAS(track.back(), ",indoor,");
}

INSTANTIATE_TEST_SUITE_P(Modes, HostileClassifierRun, kCases, kCaseName);

TEST_F(ClassifierIsolationCli, IsolatedAndInProcessGiveTheSameTrackAndAidLog) {
  std::vector<std::string> tracks, logs;
  for (const char* isolation : {"process", "in-process"}) {
    const testing::CliRun r = run(hostile("ok", std::string("    isolation: ") + isolation + "\n"),
                                  (dir_ / "track.csv").string(), "--aid-log '" + (dir_ / "aid.csv").string() + "'");
    EXPECT_EQ(r.status, 0) << r.output;
    std::ifstream t(dir_ / "track.csv"), a(dir_ / "aid.csv");
    std::stringstream ts, as;
    ts << t.rdbuf();
    as << a.rdbuf();
    tracks.push_back(ts.str());
    logs.push_back(as.str());
  }
  EXPECT_EQ(lines(tracks[0]).size(), baseline_lines());
  EXPECT_HAS(logs[0], ",classifier,1,context,,,0,proposes indoor (");
  EXPECT_EQ(tracks[0], tracks[1]);
  EXPECT_EQ(logs[0], logs[1]);
}

TEST_F(ClassifierIsolationCli, APrintingClassifierNeverReachesAStdoutTrack) {
  const std::size_t expected = baseline_lines();
  for (const char* isolation : {"process", "in-process"}) {
    const std::string err = (dir_ / "stderr.txt").string();
    const testing::CliRun r =
        run(hostile("print", std::string("    isolation: ") + isolation + "\n", 20), "-", "", err);
    EXPECT_EQ(r.status, 0) << isolation;
    const auto ls = lines(r.output);
    ASSERT_EQ(ls.size(), expected) << isolation << ":\n" << r.output;
    EXPECT_EQ(ls[0].rfind("t,x,y,z,heading_deg", 0), 0u) << ls[0];
    for (std::size_t i = 1; i < ls.size(); ++i) {
      EXPECT_EQ(std::count(ls[i].begin(), ls[i].end(), ','), std::count(ls[0].begin(), ls[0].end(), ',')) << "line " << i << ": " << ls[i];
      EXPECT_EQ(ls[i].find("hostile"), std::string::npos) << "line " << i << ": " << ls[i];
    }
    std::ifstream e(err);
    std::stringstream es;
    es << e.rdbuf();
    EXPECT_HAS(es.str(), "hostile classifier: printf at footfall 20");
    EXPECT_HAS(es.str(), "hostile classifier: puts junk");
    EXPECT_HAS(es.str(), "hostile classifier: write(1) junk");
  }
}

}  // namespace
}  // namespace pdrnav
