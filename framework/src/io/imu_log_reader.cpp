#include "pdrnav/io/imu_log_reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "pdrnav/common/error.hpp"
#include "pdrnav/common/printable.hpp"
#include "pdrnav/io/sample_index_clock.hpp"
#include "pdrnav/io/text_content.hpp"

namespace pdrnav {

namespace {

// A line must fit in this, which also bounds memory whatever the file holds.
constexpr std::size_t kMaxLine = std::size_t(1) << 20;

// stdin can be read only once: a second reader would see an empty log, not the same one.
std::atomic<bool> g_stdin_taken{false};

// Value slots of one row: time, gyro xyz, accel xyz, mag xyz.
constexpr int kSlots = 10;
constexpr int kTime = 0, kGyro = 1, kAccel = 4, kMag = 7;
constexpr const char* kSlotNames[kSlots] = {"time",    "gyro x",  "gyro y", "gyro z", "accel x",
                                            "accel y", "accel z", "mag x",  "mag y",  "mag z"};

// Clinger's fast path, about 3x faster than libstdc++'s from_chars: when the digits form an
// integer m <= 2^53 and the power of ten k is within +-22, both are exact doubles and
// m * 10^k (or m / 10^-k) is one correctly rounded operation, so the result is bit-identical
// to from_chars. Typical IMU logs never leave this path; anything else (more digits, nan,
// inf, large exponents) returns nullptr and the caller falls back to std::from_chars.
constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                             1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

inline bool digit(char c) { return static_cast<unsigned char>(c - '0') < 10; }

inline const char* parse_simple(const char* p, const char* e, double& out) {
  const bool neg = p < e && *p == '-';
  p += neg;
  std::uint64_t m = 0;
  const char* const first = p;
  while (p < e && digit(*p)) m = m * 10 + static_cast<unsigned>(*p++ - '0');
  int digits = static_cast<int>(p - first);
  int exp10 = 0;
  if (p < e && *p == '.') {
    const char* const frac = ++p;
    while (p < e && digit(*p)) m = m * 10 + static_cast<unsigned>(*p++ - '0');
    exp10 = -static_cast<int>(p - frac);
    digits -= exp10;
  }
  if (digits == 0 || digits > 19) return nullptr;
  if (p < e && (*p == 'e' || *p == 'E')) {
    const char* q = p + 1;
    const bool eneg = q < e && *q == '-';
    q += (q < e && (*q == '-' || *q == '+'));
    if (q == e || !digit(*q)) return nullptr;
    int x = 0;
    while (q < e && digit(*q) && x < 1000) x = x * 10 + (*q++ - '0');
    if (q < e && digit(*q)) return nullptr;
    exp10 += eneg ? -x : x;
    p = q;
  }
  if (m > (std::uint64_t(1) << 53) || exp10 < -22 || exp10 > 22) return nullptr;
  double v = static_cast<double>(m);
  v = exp10 < 0 ? v / kPow10[-exp10] : v * kPow10[exp10];
  out = neg ? -v : v;
  return p;
}

std::string quoted(std::string_view text) {
  // Appended, not "'" + ...: GCC 12 warns falsely (-Wrestrict) on literal + temporary.
  std::string out = "'";
  out += printable(text);
  out += '\'';
  return out;
}

bool blank(const char* s, const char* e) {
  for (; s < e; ++s)
    if (*s != ' ' && *s != '\t' && *s != '\r') return false;
  return true;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  return s;
}

bool looks_numeric(std::string_view s) {
  double v;
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace

struct ImuLogReader::Impl {
  std::string path;
  SensorProfile profile;
  ImuLogReaderOptions options;
  ImuLogReaderStats stats;

  int fd = -1;
  bool owns_fd = true;            // false for stdin
  std::size_t block = 1;          // bytes per read(2)
  std::uint64_t total = 0;
  std::uint64_t raw_offset = 0;   // file offset after the last read
  std::vector<char> buf;
  std::size_t pos = 0, end = 0;   // unparsed bytes are buf[pos, end)
  bool eof = false;

  // gzip: inflated by hand (not gzread) so that what follows a member is seen: another
  // member is read on, anything else is an error rather than silently ignored.
  bool gz = false;
  z_stream zs{};
  bool zs_init = false;
  bool member_done = false;       // between two members
  bool raw_eof = false;           // read(2) returned 0
  std::vector<unsigned char> zin; // compressed bytes; zs.next_in points into it

  std::size_t line_no = 0;        // lines consumed
  std::size_t row_line = 0;       // line of the last row returned
  std::size_t header_line = 0;
  std::size_t data_rows = 0;      // rows seen, good or skipped: the index for rate_hz time
  std::size_t header_fields = 0;  // 0 without a header

  char delim = ',';
  int need = 0;                         // fields a row must have (highest used index + 1)
  std::vector<signed char> slot_of_field;
  std::array<std::string, kSlots> labels;
  bool use_time = false, use_mag = false;
  double time_to_s = 1.0, rate_hz = 0.0;
  std::optional<SampleIndexClock> index_clock;  // time_unit: samples
  Eigen::Matrix3d gyro_m, accel_m, mag_m;  // axes * unit scale
  std::string error;                       // what the last failed row got wrong

  ~Impl() {
    if (zs_init) inflateEnd(&zs);
    if (fd >= 0 && owns_fd) ::close(fd);
  }

  [[noreturn]] void fail(std::size_t line, const std::string& what) const { throw InputError(path, line, what); }

  void open() {
    if (path == "-") {
      path = "stdin";
      if (g_stdin_taken.exchange(true)) fail(0, "already read: a stream can be read only once (save it to a file)");
      fd = STDIN_FILENO;
      owns_fd = false;
    } else {
      std::error_code ec;
      if (std::filesystem::is_directory(path, ec)) fail(0, "cannot open: is a directory");
      // A FIFO blocks here until its writer opens it, as a stream should.
      fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
      if (fd < 0) fail(0, std::string("cannot open: ") + std::strerror(errno));
    }
    // Only a regular file has a size to show progress against; a pipe or a FIFO has none.
    struct stat st {};
    if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode)) total = static_cast<std::uint64_t>(st.st_size);
    block = std::clamp<std::size_t>(options.block_size, 1, kMaxLine);
    // Enough bytes for the gzip magic and a BOM, however small the block.
    unsigned char head[3];
    std::size_t got = 0;
    while (got < sizeof head) {
      const std::size_t n = read_raw(head + got, std::min(sizeof head - got, block));
      if (n == 0) break;
      got += n;
    }
    // gzip is recognised by its magic bytes, whatever the file is called.
    if (got >= 2 && head[0] == 0x1f && head[1] == 0x8b) {
      gz = true;
      if (inflateInit2(&zs, 15 + 16) != Z_OK) fail(0, "cannot open gzip stream: out of memory");
      zs_init = true;
      zin.assign(head, head + got);
      zs.next_in = zin.data();
      zs.avail_in = static_cast<uInt>(got);
    } else {
      buf.assign(head, head + got);
      end = got;
      eof = got == 0;
    }
    // The content's first kTextCheckBytes, whatever the block size, so that the verdict is
    // the same for every block size (and covers a BOM).
    while (end < kTextCheckBytes && !eof) refill();
    const std::size_t n = std::min(end, kTextCheckBytes);
    if (const std::string why = why_not_text(std::string_view(buf.data(), n), eof && n == end); !why.empty())
      fail(0, "not a CSV text file (" + (gz ? "gzip-compressed content: " + why : why) + ")");
    if (end - pos >= 3 && std::memcmp(buf.data(), "\xEF\xBB\xBF", 3) == 0) pos = 3;  // UTF-8 BOM
  }

  // One read(2) of at most n bytes; 0 at the end of the file.
  std::size_t read_raw(void* to, std::size_t n) {
    ssize_t got;
    do got = ::read(fd, to, n);
    while (got < 0 && errno == EINTR);
    if (got < 0) fail(line_no + 1, std::string("read error: ") + std::strerror(errno));
    if (got == 0) raw_eof = true;
    raw_offset += static_cast<std::uint64_t>(got);
    return static_cast<std::size_t>(got);
  }

  // Appends one block of compressed bytes after those not yet inflated.
  void read_compressed() {
    const std::size_t keep = zs.avail_in;
    if (keep > 0 && zs.next_in != zin.data()) std::memmove(zin.data(), zs.next_in, keep);
    if (zin.size() < keep + block) zin.resize(keep + block);
    const std::size_t n = read_raw(zin.data() + keep, block);
    zs.next_in = zin.data();
    zs.avail_in = static_cast<uInt>(keep + n);
  }

  [[noreturn]] void gzip_fail(const std::string& what) const {
    fail(line_no + 1, "gzip data is truncated or corrupt: " + what);
  }

  // Inflates up to `room` bytes into buf[end...]; 0 only at the end of the last member.
  std::size_t inflate_some(std::size_t room) {
    zs.next_out = reinterpret_cast<Bytef*>(buf.data() + end);
    zs.avail_out = static_cast<uInt>(room);
    while (zs.avail_out == room) {
      if (member_done) {
        // Another member (concatenated gzip is valid gzip) or the end; anything else is not ours.
        while (zs.avail_in < 2 && !raw_eof) read_compressed();
        if (zs.avail_in == 0) return 0;
        if (zs.avail_in < 2 || zs.next_in[0] != 0x1f || zs.next_in[1] != 0x8b)
          fail(0, "unexpected data after the gzip stream at byte " +
                      std::to_string(raw_offset - zs.avail_in) + " (not another gzip member)");
        if (inflateReset(&zs) != Z_OK) gzip_fail("cannot reset the inflater");
        member_done = false;
      }
      if (zs.avail_in == 0) {
        if (raw_eof) gzip_fail("unexpected end of file");
        read_compressed();
        continue;
      }
      const int r = inflate(&zs, Z_NO_FLUSH);
      if (r == Z_STREAM_END) member_done = true;
      else if (r != Z_OK && r != Z_BUF_ERROR) gzip_fail(zs.msg ? zs.msg : "inflate error " + std::to_string(r));
    }
    return room - zs.avail_out;
  }

  // Moves the unparsed tail to the front and appends one block.
  void refill() {
    if (pos > 0) {
      std::memmove(buf.data(), buf.data() + pos, end - pos);
      end -= pos;
      pos = 0;
    }
    if (end >= kMaxLine) fail(line_no + 1, "line is longer than " + std::to_string(kMaxLine) + " bytes");
    const std::size_t room = std::min(block, kMaxLine - end);
    if (buf.size() < end + room) buf.resize(end + room);
    const std::size_t n = gz ? inflate_some(room) : read_raw(buf.data() + end, room);
    if (n == 0) eof = true;
    end += n;
  }

  // The next line without its "\n" / "\r\n"; `terminated` is false for a last line without "\n".
  bool read_line(const char*& s, const char*& e, bool& terminated) {
    for (;;) {
      const char* b = buf.data() + pos;
      // An empty buffer's data() may be null, which memchr must never see (even for 0 bytes).
      if (const void* nl = pos < end ? std::memchr(b, '\n', end - pos) : nullptr) {
        s = b;
        e = static_cast<const char*>(nl);
        pos = static_cast<std::size_t>(e - buf.data()) + 1;
        terminated = true;
        break;
      }
      if (eof) {
        if (pos == end) return false;
        s = b;
        e = buf.data() + end;
        pos = end;
        terminated = false;
        break;
      }
      refill();
    }
    ++line_no;
    if (e > s && e[-1] == '\r') --e;
    return true;
  }

  void setup() {
    delim = profile.delimiter;
    use_time = profile.time.has_value();
    if (!use_time && !(profile.rate_hz > 0.0))
      throw ConfigError("sensor profile '" + printable(profile.name) + "': rate_hz must be positive without a time column");
    time_to_s = profile.time_to_s;
    rate_hz = profile.rate_hz;
    if (use_time && profile.time_is_sample_index) {
      if (!(profile.rate_hz > 0.0))
        throw ConfigError("sensor profile '" + printable(profile.name) + "': time_unit: samples needs a positive rate_hz");
      index_clock.emplace(profile.rate_hz);
    }

    // Skip leading blank lines; the first real line is the header or the first row.
    const char *s = nullptr, *e = nullptr;
    bool terminated = false;
    for (;;) {
      if (!read_line(s, e, terminated)) fail(1, "empty file: no header and no data");
      if (!blank(s, e)) break;
    }
    std::vector<std::string_view> header;
    if (profile.has_header) {
      header_line = line_no;
      for (const char* p = s;;) {
        const char* d = static_cast<const char*>(std::memchr(p, delim, static_cast<std::size_t>(e - p)));
        header.push_back(trim(std::string_view(p, static_cast<std::size_t>((d ? d : e) - p))));
        if (!d) break;
        p = d + 1;
      }
      header_fields = header.size();
    } else {
      // Not a header: hand the line back to next().
      pos = static_cast<std::size_t>(s - buf.data());
      --line_no;
    }

    std::array<const SensorProfile::Column*, kSlots> cols{};
    if (use_time) cols[kTime] = &*profile.time;
    for (int i = 0; i < 3; ++i) {
      cols[kGyro + i] = &profile.gyro[i];
      cols[kAccel + i] = &profile.accel[i];
      if (profile.mag) cols[kMag + i] = &(*profile.mag)[std::size_t(i)];
    }

    std::array<int, kSlots> field{};
    field.fill(-1);
    std::vector<std::string> missing, missing_mag;
    int mag_found = 0;
    for (int k = 0; k < kSlots; ++k) {
      const SensorProfile::Column* c = cols[k];
      if (!c) continue;
      if (c->index < 0 && c->name.empty())
        throw ConfigError("sensor profile '" + printable(profile.name) + "': no column is set for " + kSlotNames[k]);
      if (c->index >= 0) {
        if (profile.has_header && std::size_t(c->index) >= header_fields)
          fail(header_line, std::string(kSlotNames[k]) + " column index " + std::to_string(c->index) +
                                " is beyond the header's " + std::to_string(header_fields) + " fields");
        field[k] = c->index;
      } else {
        if (!profile.has_header)
          throw ConfigError("sensor profile '" + printable(profile.name) + "': column '" + c->name +
                            "' is chosen by name but the profile has no header");
        field[k] = find_named(header, c->name);
      }
      if (k >= kMag && field[k] >= 0) ++mag_found;
      if (field[k] < 0) (k >= kMag ? missing_mag : missing).push_back(pdrnav::quoted(c->name));
    }
    use_mag = profile.mag.has_value() && !(profile.mag_optional && mag_found == 0);
    if (use_mag) missing.insert(missing.end(), missing_mag.begin(), missing_mag.end());
    if (!missing.empty()) {
      std::string list;
      for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
      bool numeric = true;
      for (const auto& h : header) numeric = numeric && looks_numeric(h);
      fail(header_line, "header lacks required column" + std::string(missing.size() > 1 ? "s " : " ") + list +
                            (numeric ? " (the first line looks like data: is the file headerless?)"
                                     : " (profile '" + printable(profile.name) + "')"));
    }

    need = 0;
    for (int k = 0; k < kSlots; ++k) {
      if (k >= kMag && !use_mag) field[k] = -1;
      if (field[k] >= 0) need = std::max(need, field[k] + 1);
    }
    slot_of_field.assign(std::size_t(need), -1);
    for (int k = 0; k < kSlots; ++k) {
      if (field[k] < 0) continue;
      auto& slot = slot_of_field[std::size_t(field[k])];
      if (slot >= 0)
        throw ConfigError("sensor profile '" + printable(profile.name) + "': " + kSlotNames[slot] + " and " + kSlotNames[k] +
                          " read the same column " + std::to_string(field[k]));
      slot = static_cast<signed char>(k);
      labels[std::size_t(k)] = profile.has_header
                                   ? "column " + quoted(header[std::size_t(field[k])])
                                   : "column " + std::to_string(field[k]) + " (" + kSlotNames[k] + ")";
    }

    gyro_m = profile.axes_to_flu * profile.gyro_to_rad_s;
    accel_m = profile.axes_to_flu * profile.accel_to_m_s2;
    mag_m = profile.axes_to_flu * profile.mag_to_uT;
  }

  // Exact name first, then "prefix:name" (SensorConnect puts a device id before the name).
  int find_named(const std::vector<std::string_view>& header, const std::string& name) const {
    for (int pass = 0; pass < 2; ++pass) {
      int found = -1;
      for (std::size_t i = 0; i < header.size(); ++i) {
        const std::string_view h = header[i];
        const bool match = pass == 0 ? h == name
                                     : h.size() > name.size() && h.ends_with(name) &&
                                           h[h.size() - name.size() - 1] == ':';
        if (!match) continue;
        if (found >= 0)
          fail(header_line, "column name '" + printable(name) + "' is ambiguous: header fields " + std::to_string(found) +
                                " and " + std::to_string(i) + " (0-based) both match");
        found = int(i);
      }
      if (found >= 0) return found;
    }
    return -1;
  }

  // Parses one row into v[]; false with `error` set when the row is bad.
  bool parse_row(const char* s, const char* e, bool terminated, double* v) {
    const char* p = s;
    int f = 0;
    for (;;) {
      const int slot = slot_of_field[std::size_t(f)];
      const char* fe;
      if (slot >= 0) {
        const char* q = p;
        while (q < e && (*q == ' ' || (*q == '\t' && delim != '\t'))) ++q;
        if (q + 1 < e && *q == '+' && q[1] != '-') ++q;  // from_chars rejects a leading '+'
        fe = parse_simple(q, e, v[slot]);
        if (!fe) {
          const auto r = std::from_chars(q, e, v[slot]);
          if (r.ec == std::errc::invalid_argument) return bad_cell(slot, p, e, terminated);
          if (r.ec == std::errc::result_out_of_range || !std::isfinite(v[slot])) {
            error = labels[std::size_t(slot)] + ": not a finite number: " + quoted(cell(p, e));
            return false;
          }
          fe = r.ptr;
        }
        while (fe < e && (*fe == ' ' || (*fe == '\t' && delim != '\t'))) ++fe;
        if (fe < e && *fe != delim) return bad_cell(slot, p, e, terminated);
      } else {
        const void* d = std::memchr(p, delim, static_cast<std::size_t>(e - p));
        fe = d ? static_cast<const char*>(d) : e;
      }
      if (++f == need) break;
      if (fe == e) {
        error = terminated ? "row has " + std::to_string(f) + " fields, expected at least " + std::to_string(need)
                           : truncated(f);
        return false;
      }
      p = fe + 1;
    }
    if (!terminated && header_fields > 0) {
      // A last line without "\n" is usually a cut write: hold it to the header's width.
      std::size_t fields = std::size_t(need);
      for (const char* q = p; q < e; ++q) fields += *q == delim;
      if (fields < header_fields) {
        error = truncated(fields);
        return false;
      }
    }
    // A sample index counts whole samples, exactly (a double holds integers up to 2^53).
    if (index_clock && !(v[kTime] == std::floor(v[kTime]) && std::abs(v[kTime]) <= 9007199254740992.0)) {
      char shown[40];
      std::snprintf(shown, sizeof shown, "%.17g", v[kTime]);
      error = labels[kTime] + ": not a whole sample index (time_unit: samples): " + shown;
      return false;
    }
    return true;
  }

  std::string truncated(std::size_t got) const {
    const std::size_t expected = std::max(header_fields, std::size_t(need));
    return "truncated last line (no newline at end of file): " + std::to_string(got) + " of " +
           std::to_string(expected) + " fields";
  }

  std::string_view cell(const char* p, const char* e) const {
    const void* d = std::memchr(p, delim, static_cast<std::size_t>(e - p));
    return trim(std::string_view(p, static_cast<std::size_t>((d ? static_cast<const char*>(d) : e) - p)));
  }

  bool bad_cell(int slot, const char* p, const char* e, bool terminated) {
    const std::string_view text = cell(p, e);
    error = (terminated ? "" : "truncated last line (no newline at end of file): ") +
            labels[std::size_t(slot)] + (text.empty() ? ": empty cell" : ": not a number: " + quoted(text));
    return false;
  }

  bool next(ImuSample& sample) {
    const char *s = nullptr, *e = nullptr;
    bool terminated = false;
    double v[kSlots];
    for (;;) {
      if (!read_line(s, e, terminated)) {
        if (data_rows == 0) fail(header_line ? header_line : 1, "no data rows after the header");
        return false;
      }
      if (s == e || ((*s == ' ' || *s == '\t') && blank(s, e))) continue;
      const std::size_t index = data_rows++;
      if (!parse_row(s, e, terminated, v)) {
        if (!options.skip_bad_rows) fail(line_no, error);
        if (stats.rows_skipped++ == 0) stats.first_skip_reason = InputError(path, line_no, error).what();
        continue;
      }
      if (index_clock) {
        sample.t = index_clock->time_of(v[kTime]);
        const SampleIndexStats& is = index_clock->stats();
        stats.index_skips = is.skips;
        stats.index_missing = is.missing;
        stats.index_wraps = is.wraps;
      } else {
        sample.t = use_time ? v[kTime] * time_to_s : static_cast<double>(index) / rate_hz;
      }
      sample.gyro.noalias() = gyro_m * Eigen::Vector3d(v[kGyro], v[kGyro + 1], v[kGyro + 2]);
      sample.accel.noalias() = accel_m * Eigen::Vector3d(v[kAccel], v[kAccel + 1], v[kAccel + 2]);
      if (use_mag) sample.mag.noalias() = mag_m * Eigen::Vector3d(v[kMag], v[kMag + 1], v[kMag + 2]);
      else sample.mag.setZero();
      sample.has_mag = use_mag;
      row_line = line_no;
      ++stats.rows_read;
      return true;
    }
  }
};

ImuLogReader::ImuLogReader(const std::string& path, SensorProfile profile, ImuLogReaderOptions options)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->profile = std::move(profile);
  impl_->options = options;
  impl_->open();
  impl_->setup();
}

ImuLogReader::~ImuLogReader() = default;

bool ImuLogReader::next(ImuSample& sample) { return impl_->next(sample); }
const std::string& ImuLogReader::path() const { return impl_->path; }
std::size_t ImuLogReader::line() const { return impl_->row_line; }
bool ImuLogReader::has_mag() const { return impl_->use_mag; }

std::uint64_t ImuLogReader::bytes_consumed() const {
  // Plain files are exact to the parsed byte; gzip knows how much it has inflated from.
  return impl_->gz ? impl_->raw_offset - impl_->zs.avail_in : impl_->raw_offset - (impl_->end - impl_->pos);
}

std::uint64_t ImuLogReader::bytes_total() const { return impl_->total; }
const ImuLogReaderStats& ImuLogReader::stats() const { return impl_->stats; }

}  // namespace pdrnav
