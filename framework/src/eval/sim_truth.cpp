#include "pdrnav/eval/sim_truth.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <utility>

#include "csv_table.hpp"
#include "pdrnav/common/error.hpp"

namespace pdrnav::eval {

namespace {

std::string shortest(double v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc{} ? std::string(buf, end) : std::string("?");
}

double wrap180(double deg) { return std::remainder(deg, 360.0); }

double wrap360(double deg) {
  deg = std::fmod(deg, 360.0);
  if (deg < 0.0) deg += 360.0;
  return deg >= 360.0 ? 0.0 : deg;  // -1e-17 + 360 rounds to 360
}

// CsvTable::column() throws when a column is absent; the anomaly columns may be (files
// written before them).
std::optional<std::size_t> optional_column(const detail::CsvTable& csv, std::string_view name) {
  try {
    return csv.column(name);
  } catch (const InputError&) {
    return std::nullopt;
  }
}

struct AnomalyColumns {
  std::size_t uT, heading_deg;
};

// Both or neither: one alone is a damaged or hand-edited file.
std::optional<AnomalyColumns> anomaly_columns(const detail::CsvTable& csv) {
  const auto cu = optional_column(csv, "anomaly_uT");
  const auto ch = optional_column(csv, "anomaly_heading_deg");
  if (cu && ch) return AnomalyColumns{*cu, *ch};
  if (cu) csv.fail("missing column 'anomaly_heading_deg' (anomaly_uT needs it)");
  if (ch) csv.fail("missing column 'anomaly_uT' (anomaly_heading_deg needs it)");
  return std::nullopt;
}

void read_anomaly(const detail::CsvTable& csv, const AnomalyColumns& c, SimFootfall& f) {
  f.anomaly_uT = csv.number(c.uT);
  if (f.anomaly_uT < 0.0) csv.fail("column 'anomaly_uT': negative");
  f.anomaly_heading_deg = csv.number(c.heading_deg);
  if (f.anomaly_heading_deg < 0.0 || f.anomaly_heading_deg > 180.0) {
    csv.fail("column 'anomaly_heading_deg': outside [0, 180]");
  }
}

}  // namespace

SimTruthFiles sim_truth_files(const std::string& dir) {
  const std::filesystem::path d(dir);
  return {(d / "truth.csv").string(), (d / "footfalls.csv").string(), (d / "meta.json").string()};
}

TruthReader::TruthReader(const std::string& path)
    : csv_(std::make_unique<detail::CsvTable>(path)),
      ct_(csv_->column("t")),
      cx_(csv_->column("x")),
      cy_(csv_->column("y")),
      cz_(csv_->column("z")),
      ch_(csv_->column("heading_deg")),
      cs_(csv_->column("stance")),
      cc_(csv_->column("context")) {}

TruthReader::~TruthReader() = default;

const std::string& TruthReader::path() const { return csv_->path(); }
std::size_t TruthReader::line() const { return csv_->line(); }

bool TruthReader::next(TruthSample& s) {
  if (!csv_->next_row()) return false;
  s.t = csv_->number(ct_);
  s.x = csv_->number(cx_);
  s.y = csv_->number(cy_);
  s.z = csv_->number(cz_);
  s.heading_deg = csv_->number(ch_);
  const long long stance = csv_->integer(cs_);
  if (stance != 0 && stance != 1) csv_->fail("column 'stance': must be 0 or 1");
  s.stance = stance == 1;
  if (csv_->text(cc_).empty()) csv_->fail("column 'context': empty cell");
  s.context.assign(csv_->text(cc_));
  // Interpolation needs a strictly increasing clock.
  if (have_previous_ && !(s.t > previous_t_)) csv_->fail("column 't': time does not increase");
  have_previous_ = true;
  previous_t_ = s.t;
  return true;
}

std::vector<TruthPose> sample_truth(const std::string& truth_path,
                                    const std::vector<double>& times,
                                    std::vector<ContextChange>* context_changes) {
  for (std::size_t i = 1; i < times.size(); ++i) {
    if (times[i] < times[i - 1]) throw std::invalid_argument("sample times decrease");
  }
  TruthReader reader(truth_path);
  TruthSample prev;
  TruthSample cur;
  if (!reader.next(prev)) throw InputError(truth_path, 0, "no samples");
  if (!times.empty() && times.front() < prev.t) {
    throw InputError(truth_path, 0,
                     "starts at t=" + shortest(prev.t) + " s, after the track's footfall at t=" +
                         shortest(times.front()) + " s");
  }

  std::vector<TruthPose> out;
  out.reserve(times.size());
  std::size_t k = 0;
  // Times at the first sample (the only place the loop below cannot reach with one sample).
  for (; k < times.size() && times[k] == prev.t; ++k) {
    out.push_back({prev.t, prev.x, prev.y, prev.z, wrap360(prev.heading_deg), 0.0, prev.context});
  }
  if (context_changes) context_changes->clear();
  double path_prev = 0.0;  // at `prev`
  while (reader.next(cur)) {
    if (context_changes && cur.context != prev.context) context_changes->push_back({cur.t, prev.context, cur.context});
    const double step = std::hypot(cur.x - prev.x, cur.y - prev.y);
    for (; k < times.size() && times[k] <= cur.t; ++k) {
      const double f = (times[k] - prev.t) / (cur.t - prev.t);
      TruthPose p;
      p.t = times[k];
      p.x = prev.x + f * (cur.x - prev.x);
      p.y = prev.y + f * (cur.y - prev.y);
      p.z = prev.z + f * (cur.z - prev.z);
      p.heading_deg = wrap360(prev.heading_deg + f * wrap180(cur.heading_deg - prev.heading_deg));
      p.path_m = path_prev + f * step;
      p.context = f <= 0.5 ? prev.context : cur.context;
      out.push_back(std::move(p));
    }
    path_prev += step;
    std::swap(prev, cur);
  }
  // A track CSV rounds its times to 0.1 ms, so the last footfall of a log whose rate does not
  // divide that (e.g. 600 Hz) may read up to 50 us past the truth's last sample: it is that pose.
  constexpr double kTrackTimeResolutionS = 1e-4;
  for (; k < times.size() && times[k] <= prev.t + kTrackTimeResolutionS; ++k) {
    out.push_back({times[k], prev.x, prev.y, prev.z, wrap360(prev.heading_deg), path_prev, prev.context});
  }
  if (k < times.size()) {
    throw InputError(truth_path, 0,
                     "ends at t=" + shortest(prev.t) + " s, before the track's footfall at t=" +
                         shortest(times[k]) + " s");
  }
  return out;
}

std::vector<SimFootfall> read_sim_footfalls_csv(const std::string& path) {
  detail::CsvTable csv(path);
  const auto ci = csv.column("index");
  const auto ct = csv.column("t");
  const auto cx = csv.column("x");
  const auto cy = csv.column("y");
  const auto cz = csv.column("z");
  const auto ch = csv.column("heading_deg");
  const auto cc = csv.column("context");
  const auto ca = anomaly_columns(csv);
  std::vector<SimFootfall> out;
  while (csv.next_row()) {
    SimFootfall f;
    f.index = csv.integer(ci);
    f.t = csv.number(ct);
    f.x = csv.number(cx);
    f.y = csv.number(cy);
    f.z = csv.number(cz);
    f.heading_deg = csv.number(ch);
    if (csv.text(cc).empty()) csv.fail("column 'context': empty cell");
    f.context = csv.text(cc);
    if (ca) read_anomaly(csv, *ca, f);
    if (!out.empty() && f.index <= out.back().index) {
      csv.fail("column 'index': index does not increase");
    }
    if (!out.empty() && !(f.t > out.back().t)) csv.fail("column 't': time does not increase");
    out.push_back(std::move(f));
  }
  return out;
}

std::optional<std::uint64_t> read_sim_seed(const std::string& meta_path) {
  std::ifstream in(meta_path, std::ios::binary);
  if (!in) return std::nullopt;
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  auto at = text.find("\"seed\"");
  if (at == std::string::npos) return std::nullopt;
  at += 6;
  const auto skip_space = [&] {
    while (at < text.size() && (text[at] == ' ' || text[at] == '\t' || text[at] == '\n' ||
                                text[at] == '\r')) {
      ++at;
    }
  };
  skip_space();
  if (at >= text.size() || text[at] != ':') return std::nullopt;
  ++at;
  skip_space();
  std::uint64_t seed = 0;
  const char* first = text.data() + at;
  const char* last = text.data() + text.size();
  const auto [end, ec] = std::from_chars(first, last, seed);
  // "12.5" or "1e3" is not an integer seed.
  if (ec != std::errc{} || (end != last && (*end == '.' || *end == 'e' || *end == 'E'))) {
    return std::nullopt;
  }
  return seed;
}

}  // namespace pdrnav::eval
