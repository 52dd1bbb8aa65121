// The PDR core where the foundation failed on unseen data (issue 9): a log that starts in
// motion, high and low sample rates, an INS that lost its velocity, gaps in the samples, a foot raised and lowered in place (slow, not still), a log with
// no stance at all, and the rolling foot whose stance motion a plain ZUPT erases.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "pdrnav/eval/ground_truth.hpp"
#include "pdrnav/eval/scoring.hpp"
#include "pdrnav/eval/track_file.hpp"
#include "scratch_dir_test.hpp"

namespace pdrnav::testing {
namespace {

namespace fs = std::filesystem;

const std::string kConfig = PDRNAV_CONFIG_DIR;
const std::string kData = PDRNAV_TEST_DATA_DIR;

class CoreStarts : public ScratchDirTest {
 protected:
  std::string cli(const std::string& args, int expect_status = 0) {
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.status, expect_status) << args << "\n" << r.output;
    return r.output;
  }
  // sampling: "point" or "average"; "" keeps the scenario's.
  std::string simulate(const std::string& scenario_path, int seed, double rate_hz, const std::string& sampling = "") {
    const std::string out =
        (dir_ / ("sim_" + std::to_string(seed) + "_" + std::to_string(static_cast<int>(rate_hz)) + sampling)).string();
    cli("simulate --scenario '" + scenario_path + "' --output '" + out + "' --seed " + std::to_string(seed) +
        " --rate " + std::to_string(rate_hz) + (sampling.empty() ? "" : " --sampling " + sampling) + " --json");
    return out;
  }
  std::string run(const std::string& input, const std::string& track, const std::string& extra = "",
                  const std::string& config = kConfig + "/pdr-only.yaml") {
    return cli("run --config '" + config + "' --input '" + input + "' --output '" + track + "' --no-progress --json " + extra);
  }
};

// Lines of a text file.
std::vector<std::string> lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

double first_number(const std::string& line) { return std::stod(line.substr(0, line.find(','))); }

// A real walk cut in mid-swing, after its first footfalls: tracked from its first stance, and
// as well as the whole walk from there (the GCPs re-based on the first stride after the cut).
TEST_F(CoreStarts, WalkCutInMidSwingIsTrackedFromItsFirstStance) {
  const std::string canonical = (dir_ / "walk32.csv").string();
  cli("convert --input '" + kData + "/lord-3dm-gx5-25/SensorConnectData_32.csv.gz' --sensor lord-3dm-gx5-25 --output '" +
      canonical + "'");
  // 5.3 s is mid-swing between the stances that end at 4.87 s and 6.03 s (strides 4 and 5).
  const double cut = 5.3;
  {
    const auto all = lines(canonical);
    std::ofstream out((dir_ / "cut.csv").string());
    out << all.front() << "\n";
    for (std::size_t i = 1; i < all.size(); ++i)
      if (first_number(all[i]) >= cut) out << all[i] << "\n";
  }
  const std::string track = (dir_ / "cut_track.csv").string();
  const std::string json = run((dir_ / "cut.csv").string(), track);
  EXPECT_NE(json.find("the log starts in motion: aligned on the first stance"), std::string::npos) << json;
  EXPECT_GT(json_number(json, "footfalls"), 50.0) << json;
  EXPECT_LT(json_number(json, "aligned_at_s"), 6.1);  // the stance that ends stride 5 at 6.03 s

  // The GCPs from stride 5 on, stride 5 the new start.
  const auto gcp = lines(kData + "/lord-3dm-gx5-25/SensorConnectData_32_GCP.csv");
  const auto times = lines(kData + "/lord-3dm-gx5-25/SensorConnectData_32_strideIndex_timestamp_gcpX_gcpY.csv");
  std::ofstream g((dir_ / "cut_GCP.csv").string()), t((dir_ / "cut_times.csv").string());
  g << gcp.front() << "\n";
  t << times.front() << "\n";
  for (std::size_t i = 1 + 5; i < gcp.size(); ++i) {
    g << (i - 1 - 5) << gcp[i].substr(gcp[i].find(',')) << "\n";
    t << times[i] << "\n";
  }
  g.close();
  t.close();
  const auto truth = eval::read_gcp_ground_truth((dir_ / "cut_GCP.csv").string(), (dir_ / "cut_times.csv").string());
  const eval::GcpScore score = eval::score_gcp(eval::read_track_csv(track), truth);
  std::printf("[ figures  ] walk 32 from %.1f s (mid-swing): %zu strides, %zu missed, mean %.2f %% max %.2f %% of %.1f m, "
              "stride ratio %.4f\n",
              cut, score.strides, score.missed, score.mean_pct, score.max_pct, score.distance_m,
              score.stride_stats.stride_ratio_median);
  EXPECT_LE(score.missed, 1u);
  EXPECT_NEAR(score.stride_stats.stride_ratio_median, 1.0, 0.01);
  // Without a rest the gyro bias is unknown (this unit's is about -0.3 deg/s about the
  // vertical, learnt in the rest the whole walk starts with), so the heading drifts: 2.7 %
  // mean here against 0.74 % for the whole walk.
  double walked = 0.0, worst = 0.0;
  for (const auto& r : score.stride_stats.rows)
    if ((walked = r.distance_m) <= 20.0) worst = std::max(worst, r.error_m);
  std::printf("[ figures  ] ... largest error over the first 20 m: %.2f m\n", worst);
  EXPECT_LT(worst, 1.0);
  EXPECT_GT(walked, 70.0);
  EXPECT_LT(score.mean_pct, 4.0);
}

// The alignment's stillness is the detector's own test, so high rates (where per-sample gyro
// noise is larger) align and track like 200 Hz.
TEST_F(CoreStarts, HighSampleRatesAreTracked) {
  for (double rate : {400.0, 1000.0}) {
    const std::string sim = simulate(kConfig + "/scenarios/short.yaml", 1, rate);
    const std::string track = sim + "/track.csv";
    const std::string json = run(sim + "/imu.csv", track);
    const std::string score = cli("evaluate --truth '" + sim + "' '" + track + "' --align 5 --json");
    std::printf("[ figures  ] short at %.0f Hz: %s footfalls, missed %.0f, mean %.2f %% max %.2f %%, stride ratio %.4f\n",
                rate, std::to_string(static_cast<int>(json_number(json, "footfalls"))).c_str(),
                json_number(score, "missed"), json_number(score, "mean_pct"), json_number(score, "max_pct"),
                json_number(score, "stride_ratio"));
    EXPECT_LE(json_number(score, "missed"), 1.0) << rate;
    EXPECT_LT(json_number(score, "mean_pct"), 1.5) << rate;
    EXPECT_NEAR(json_number(score, "stride_ratio"), 1.0, 0.01) << rate;
    fs::remove_all(sim);
  }
}

// Low rates, sampled two ways: at the sample's instant (no anti-alias filter: the heel
// strike's 40 Hz burst aliases, and every swing lands with a velocity error the filter's
// model does not admit) and as the mean over the interval (an oversampling sensor).
// Before the velocity gate yielded, the first gave 26 footfalls of 265 at 60 Hz.
TEST_F(CoreStarts, LowSampleRatesAreTrackedWithAndWithoutAntiAliasing) {
  for (const char* sampling : {"point", "average"}) {
    for (double rate : {60.0, 100.0}) {
      const std::string out = simulate(kConfig + "/scenarios/short.yaml", 1, rate, sampling);
      const std::string json = run(out + "/imu.csv", out + "/track.csv");
      const std::string score = cli("evaluate --truth '" + out + "' '" + out + "/track.csv' --align 5 --json");
      std::printf("[ figures  ] short at %.0f Hz, %s sampling: %.0f footfalls, missed %.0f, mean %.2f %% max %.2f %%, "
                  "stride ratio %.4f\n",
                  rate, sampling, json_number(json, "footfalls"), json_number(score, "missed"),
                  json_number(score, "mean_pct"), json_number(score, "max_pct"), json_number(score, "stride_ratio"));
      EXPECT_LE(json_number(score, "missed"), 3.0) << sampling << " " << rate;
      EXPECT_LE(json_number(json, "footfalls"), 265.0 + 5.0) << sampling << " " << rate;
      EXPECT_NEAR(json_number(score, "stride_ratio"), 1.0, 0.01) << sampling << " " << rate;
      EXPECT_LT(json_number(score, "mean_pct"), 3.0) << sampling << " " << rate;
    }
  }
}

// At 60 Hz sampled at the instant a heel strike's burst is one sample or none, and every
// swing lands 0.8-1.4 m/s off. The velocity gate's variance holds what the sampling may hide
// (the swing's second differences), so those landings are stances; before, the gate refused
// 2-3 of them per walk (seeds 1-3) until it yielded 3 s later.
TEST_F(CoreStarts, AliasedLandingsAreStances) {
  for (int seed : {1, 2, 3}) {
    const std::string out = simulate(kConfig + "/scenarios/short.yaml", seed, 60.0, "point");
    run(out + "/imu.csv", out + "/track.csv");
    const std::string score = cli("evaluate --truth '" + out + "' '" + out + "/track.csv' --align 5 --json");
    std::printf("[ figures  ] short at 60 Hz point-sampled, seed %d: missed %.0f, mean %.2f %%\n", seed,
                json_number(score, "missed"), json_number(score, "mean_pct"));
    EXPECT_LE(json_number(score, "missed"), 1.0) << seed;
    EXPECT_LT(json_number(score, "mean_pct"), 3.0) << seed;
  }
}

// A run (walk 35) read as a plain canonical CSV: the profile that says where its gyro clips
// (500 deg/s) is not there, so the clipped swings leave velocity errors the filter does not
// expect and the velocity gate refuses the stances after them. No swing lasts 3 s: then the
// gate yields, and the walk is tracked again (with the clipping unmodelled its heading is
// poor; the point is that it is not lost). With the gate never yielding: 5 footfalls of 29.
TEST_F(CoreStarts, AnInsThatLostItsVelocityFindsItsStancesAgain) {
  const std::string canonical = (dir_ / "walk35.csv").string();
  cli("convert --input '" + kData + "/lord-3dm-gx5-25/SensorConnectData_35.csv.gz' --sensor lord-3dm-gx5-25 --output '" +
      canonical + "'");
  const std::string never = write("never.yaml", "version: 1\npdr:\n  detector:\n    velocity_gate_max_s: 0\n");
  const std::string json_never = run(canonical, (dir_ / "never.csv").string(), "", never);
  const std::string json = run(canonical, (dir_ / "track.csv").string());
  const auto truth = eval::read_gcp_ground_truth(kData + "/lord-3dm-gx5-25/SensorConnectData_35_GCP.csv",
                                                 kData + "/lord-3dm-gx5-25/SensorConnectData_35_strideIndex_timestamp_gcpX_gcpY.csv");
  const eval::GcpScore score = eval::score_gcp(eval::read_track_csv((dir_ / "track.csv").string()), truth);
  std::printf("[ figures  ] walk 35 without its gyro range: %.0f footfalls (gate never yielding: %.0f), %zu of %zu strides "
              "missed\n",
              json_number(json, "footfalls"), json_number(json_never, "footfalls"), score.missed, score.strides);
  EXPECT_LT(json_number(json_never, "footfalls"), 10.0);
  EXPECT_GE(json_number(json, "footfalls"), 25.0);
  EXPECT_LE(score.missed, 4u);
  EXPECT_NE(json.find("stances taken although the INS velocity disagreed"), std::string::npos) << json;
  EXPECT_EQ(json_never.find("stances taken although"), std::string::npos);
}

// Five 0.3-s dropouts in a real walk (a radio link losing packets), each where it falls: in a
// swing, a stance or a corner. Integrated over in one step, a gap in a swing loses the foot's
// rotation in it and the heading after it is off by tens of degrees; bridged with the last
// stride, the next stance corrects what the template got wrong. A 10-s gap (the walker may
// have gone anywhere) is not bridged.
TEST_F(CoreStarts, GapsInTheSamplesAreBridgedWithTheLastStride) {
  const std::string canonical = (dir_ / "walk32.csv").string();
  cli("convert --input '" + kData + "/lord-3dm-gx5-25/SensorConnectData_32.csv.gz' --sensor lord-3dm-gx5-25 --output '" +
      canonical + "'");
  const auto all = lines(canonical);
  const auto cut = [&](const std::string& name, const std::vector<double>& starts, double length) {
    std::ofstream out((dir_ / name).string());
    out << all.front() << "\n";
    for (std::size_t i = 1; i < all.size(); ++i) {
      const double t = first_number(all[i]);
      bool lost = false;
      for (double a : starts) lost |= t >= a && t < a + length;
      if (!lost) out << all[i] << "\n";
    }
    return (dir_ / name).string();
  };
  const std::string gappy = cut("gaps.csv", {12.1, 24.2, 36.3, 48.4, 60.5}, 0.3);
  const auto truth = eval::read_gcp_ground_truth(kData + "/lord-3dm-gx5-25/SensorConnectData_32_GCP.csv",
                                                 kData + "/lord-3dm-gx5-25/SensorConnectData_32_strideIndex_timestamp_gcpX_gcpY.csv");
  const std::string never = write("never.yaml", "version: 1\npdr:\n  timing:\n    max_bridge_s: 0\n");
  const std::string json = run(gappy, (dir_ / "bridged.csv").string());
  const std::string json_never = run(gappy, (dir_ / "unbridged.csv").string(), "", never);
  const eval::GcpScore bridged = eval::score_gcp(eval::read_track_csv((dir_ / "bridged.csv").string()), truth);
  const eval::GcpScore unbridged = eval::score_gcp(eval::read_track_csv((dir_ / "unbridged.csv").string()), truth);
  std::printf("[ figures  ] walk 32 with five 0.3-s gaps: bridged mean %.2f %% max %.2f %% (%zu missed); integrated over "
              "in one step %.2f %% / %.2f %% (%zu missed)\n",
              bridged.mean_pct, bridged.max_pct, bridged.missed, unbridged.mean_pct, unbridged.max_pct, unbridged.missed);
  EXPECT_NE(json.find("5 gaps bridged with the walker's last stride"), std::string::npos) << json;
  EXPECT_EQ(json_number(json, "gaps_bridged"), 5.0);
  EXPECT_EQ(json_never.find("gaps bridged"), std::string::npos);
  EXPECT_LE(bridged.missed, 1u);
  EXPECT_NEAR(bridged.stride_stats.stride_ratio_median, 1.0, 0.01);
  EXPECT_LT(bridged.mean_pct, 1.2);
  EXPECT_LT(bridged.max_pct, 2.5);
  EXPECT_GT(unbridged.mean_pct, 3.0 * bridged.mean_pct);

  const std::string long_gap = cut("long.csv", {30.0}, 10.0);
  const std::string json_long = run(long_gap, (dir_ / "long_track.csv").string());
  EXPECT_EQ(json_number(json_long, "gaps_bridged"), 0.0) << json_long;
  EXPECT_NE(json_long.find("1 gaps (longest 10"), std::string::npos) << json_long;
}

// The simulator's lossy link (imu.dropouts): 6 gaps a minute of 0.2 s mean, up to 1 s, on the
// 5-minute `short` walk, scored against the truth of every sample.
TEST_F(CoreStarts, SimulatedDropoutsAreBridged) {
  const std::string out = (dir_ / "lossy").string();
  cli("simulate --scenario '" + kConfig + "/scenarios/short.yaml' --output '" + out + "' --seed 1 --dropouts 6 --json");
  const std::string never = write("never.yaml", "version: 1\npdr:\n  timing:\n    max_bridge_s: 0\n");
  const std::string json = run(out + "/imu.csv", out + "/bridged.csv");
  run(out + "/imu.csv", out + "/unbridged.csv", "", never);
  const std::string bridged = cli("evaluate --truth '" + out + "' '" + out + "/bridged.csv' --align 5 --json");
  const std::string unbridged = cli("evaluate --truth '" + out + "' '" + out + "/unbridged.csv' --align 5 --json");
  std::printf("[ figures  ] short, 6 dropouts a minute: %.0f gaps, %.0f bridged; mean %.2f %% max %.2f %% (%.0f missed), "
              "in one step %.2f %% / %.2f %% (%.0f missed)\n",
              json_number(json, "gaps"), json_number(json, "gaps_bridged"), json_number(bridged, "mean_pct"),
              json_number(bridged, "max_pct"), json_number(bridged, "missed"), json_number(unbridged, "mean_pct"),
              json_number(unbridged, "max_pct"), json_number(unbridged, "missed"));
  EXPECT_GE(json_number(json, "gaps_bridged"), 15.0);
  EXPECT_LE(json_number(bridged, "missed"), 1.0);
  EXPECT_LT(json_number(bridged, "mean_pct"), 1.2);  // 0.76 % without dropouts
  EXPECT_GT(json_number(unbridged, "mean_pct"), 2.0 * json_number(bridged, "mean_pct"));
}

// Dropouts where a bridge can go wrong, 6 a minute on seed 1 (PDR-only, mean %): after the
// 180-deg turns of `building-wings` (repeating the turning stride turned the track again:
// 7.4 %), and in the rests of `tunnel-bend` (one sample held, and learnt by the rest update as
// a bias: 10.1 %). Both better than integrating the gaps in one step.
TEST_F(CoreStarts, DropoutsAfterCornersAndInRestsAreBridged) {
  const std::string never = write("never.yaml", "version: 1\npdr:\n  timing:\n    max_bridge_s: 0\n");
  for (const char* scenario : {"building-wings", "tunnel-bend"}) {
    const std::string out = (dir_ / scenario).string();
    cli("simulate --scenario '" + kConfig + "/scenarios/" + scenario + ".yaml' --output '" + out +
        "' --seed 1 --dropouts 6 --json");
    run(out + "/imu.csv", out + "/bridged.csv");
    run(out + "/imu.csv", out + "/unbridged.csv", "", never);
    const std::string bridged = cli("evaluate --truth '" + out + "' '" + out + "/bridged.csv' --align 5 --json");
    const std::string unbridged = cli("evaluate --truth '" + out + "' '" + out + "/unbridged.csv' --align 5 --json");
    std::printf("[ figures  ] %s, 6 dropouts a minute: bridged mean %.2f %% max %.2f %%, in one step %.2f %% / %.2f %%\n",
                scenario, json_number(bridged, "mean_pct"), json_number(bridged, "max_pct"),
                json_number(unbridged, "mean_pct"), json_number(unbridged, "max_pct"));
    EXPECT_LT(json_number(bridged, "mean_pct"), 2.0) << scenario;
    EXPECT_LT(json_number(bridged, "mean_pct"), json_number(unbridged, "mean_pct")) << scenario;
    fs::remove_all(out);
  }
}

// A log in which the sensor is never still (here: only the swing of one stride, repeated) is a
// failed run with a one-line reason, not an empty success.
TEST_F(CoreStarts, NoStanceAtAllIsAnError) {
  std::ostringstream csv;
  csv << "t,gx,gy,gz,ax,ay,az\n";
  for (int k = 0; k < 2000; ++k) {
    const double t = k * 0.005;
    csv << t << "," << 3.0 * std::sin(7.0 * t) << ",0.5,0.2," << 2.0 * std::cos(5.0 * t) << ",1.0,"
        << 9.8 + 4.0 * std::sin(9.0 * t) << "\n";
  }
  const std::string input = write("moving.csv", csv.str());
  const CliRun r = run_cli("run --config '" + kConfig + "/pdr-only.yaml' --input '" + input + "' --output '" +
                           (dir_ / "t.csv").string() + "' --no-progress --json");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("\"warnings\":[\"no stance found"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("pdrnav: error: " + input + ": no stance found in 2000 samples"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "t.csv"));  // the (empty) track is still written
}

// A foot raised 0.3-0.65 m and put down in place, again and again: slow, not still. No
// footfall while it moves, no height drift (issue 9, item 4).
TEST_F(CoreStarts, FootRaisedAndLoweredInPlaceGivesNoFootfallInTheAir) {
  const std::string scenario = write("lifts.yaml", R"(name: lifts in place
start_heading_deg: 0
gait: {start_still_s: 5, end_still_s: 3}
segments:
  - {type: straight, length_m: 6}
  - {type: lift, count: 8, height_m: 0.3, duration_s: 2.0, rest_s: 0.8}
  - {type: lift, count: 8, height_m: 0.65, duration_s: 3.0, rest_s: 0.8}
  - {type: straight, length_m: 6}
)");
  const std::string sim = simulate(scenario, 1, 200.0);
  const std::string track = sim + "/track.csv";
  run(sim + "/imu.csv", track);
  // Truth: position at every sample; speed from its differences.
  std::vector<double> tt, tz, speed;
  {
    const auto truth = lines(sim + "/truth.csv");
    std::vector<double> x, y;
    for (std::size_t i = 1; i < truth.size(); ++i) {
      std::stringstream ss(truth[i]);
      std::string c;
      std::vector<double> v;
      for (int k = 0; k < 4 && std::getline(ss, c, ','); ++k) v.push_back(std::stod(c));
      tt.push_back(v[0]);
      x.push_back(v[1]);
      y.push_back(v[2]);
      tz.push_back(v[3]);
    }
    for (std::size_t i = 0; i < tt.size(); ++i) {
      const std::size_t a = i == 0 ? 0 : i - 1, b = std::min(i + 1, tt.size() - 1);
      speed.push_back(std::hypot(std::hypot(x[b] - x[a], y[b] - y[a]), tz[b] - tz[a]) / (tt[b] - tt[a]));
    }
  }
  const auto rows = eval::read_track_csv(track);
  int fast = 0;
  double worst_z = 0.0;
  for (const auto& r : rows) {
    const std::size_t k = std::min<std::size_t>(
        static_cast<std::size_t>(std::lower_bound(tt.begin(), tt.end(), r.t) - tt.begin()), tt.size() - 1);
    fast += speed[k] > 0.2;
    worst_z = std::max(worst_z, std::abs(r.z - tz[k]));
  }
  const auto truth_stances = lines(sim + "/footfalls.csv").size() - 1;
  std::printf("[ figures  ] lifts: %zu footfalls for %zu truth stances, %d while the foot moves > 0.2 m/s, height error "
              "at most %.2f m\n",
              rows.size(), truth_stances, fast, worst_z);
  EXPECT_EQ(fast, 0);
  EXPECT_LT(worst_z, 0.6);
  EXPECT_GE(rows.size() + 2, truth_stances);
  EXPECT_LE(rows.size(), truth_stances + 2);
}

// The simulated foot rolls over its sole: a plain ZUPT (no rolling contact) makes its strides
// short, as on real walks; the rolling contact does not, and learns the sensor's height.
TEST_F(CoreStarts, SimulatedRollingFootShowsTheStrideShortfallOfAPlainZupt) {
  const std::string sim = simulate(kConfig + "/scenarios/short.yaml", 2, 200.0);
  const std::string plain = write("plain.yaml", "version: 1\npdr:\n  filter:\n    rolling_height_m: 0\n"
                                                "    rolling_height_sigma_m: 0\n");
  run(sim + "/imu.csv", sim + "/plain.csv", "", plain);
  const std::string rolling = run(sim + "/imu.csv", sim + "/rolling.csv");
  const double r_plain =
      json_number(cli("evaluate --truth '" + sim + "' '" + sim + "/plain.csv' --align 5 --json"), "stride_ratio");
  const double r_rolling =
      json_number(cli("evaluate --truth '" + sim + "' '" + sim + "/rolling.csv' --align 5 --json"), "stride_ratio");
  std::printf("[ figures  ] simulated rolling foot: stride ratio plain ZUPT %.4f, rolling contact %.4f (height %.3f m, "
              "truth 0.07 m)\n",
              r_plain, r_rolling, json_number(rolling, "rolling_height_m"));
  EXPECT_LT(r_plain, 0.995);
  EXPECT_NEAR(r_rolling, 1.0, 0.005);
  EXPECT_GT(json_number(rolling, "rolling_height_m"), 0.03);
  EXPECT_LT(json_number(rolling, "rolling_height_m"), 0.09);
}

}  // namespace
}  // namespace pdrnav::testing
