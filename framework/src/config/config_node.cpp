#include "pdrnav/config/config_node.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <limits>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <sstream>

#include "pdrnav/common/error.hpp"
#include "pdrnav/common/printable.hpp"

namespace pdrnav {

struct ConfigNode::Document {
  std::string file;
  YAML::Node root;
};

namespace {
std::string format_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
std::string range_text(double min, double max) {
  if (std::isinf(min)) return "<= " + format_number(max);
  if (std::isinf(max)) return ">= " + format_number(min);
  return "in [" + format_number(min) + ", " + format_number(max) + "]";
}
}  // namespace

ConfigNode::ConfigNode(std::shared_ptr<const Document> doc, const YAML::Node& node, std::string path)
    : doc_(std::move(doc)),
      node_(std::make_unique<YAML::Node>(node)),
      path_(std::move(path)),
      read_keys_(std::make_shared<std::set<std::string>>()) {}

ConfigNode::ConfigNode(const ConfigNode& o)
    : doc_(o.doc_), node_(std::make_unique<YAML::Node>(*o.node_)), path_(o.path_), read_keys_(o.read_keys_) {}

ConfigNode& ConfigNode::operator=(const ConfigNode& o) {
  if (this != &o) {
    doc_ = o.doc_;
    node_ = std::make_unique<YAML::Node>(*o.node_);
    path_ = o.path_;
    read_keys_ = o.read_keys_;
  }
  return *this;
}

ConfigNode::~ConfigNode() = default;

ConfigNode ConfigNode::parse(const std::string& text, const std::string& origin) {
  auto doc = std::make_shared<Document>();
  doc->file = origin;
  try {
    doc->root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  if (doc->root.IsNull()) doc->root = YAML::Node(YAML::NodeType::Map);
  if (!doc->root.IsMap()) throw ConfigError(origin + ":1: the document must be a mapping of keys");
  return ConfigNode(doc, doc->root, "");
}

ConfigNode ConfigNode::load_file(const std::string& file) {
  // O_NONBLOCK so a FIFO does not block the open; fstat on the open descriptor, so what is
  // checked is what is read.
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw ConfigError(file + ": cannot open configuration file: " + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw ConfigError(file + ": cannot open configuration file: " + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    throw ConfigError(file + ": cannot open configuration file: " +
                      (S_ISDIR(st.st_mode) ? "is a directory" : "not a regular file"));
  auto too_big = [&] {
    throw ConfigError(file + ": configuration file is larger than " + std::to_string(kMaxFileBytes >> 20) +
                      " MiB; refused before parsing");
  };
  if (static_cast<std::uintmax_t>(st.st_size) > kMaxFileBytes) too_big();
  std::string text(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t got = 0;
  for (;;) {
    if (got == text.size()) {
      if (text.size() > kMaxFileBytes) too_big();
      text.resize(std::min(text.size() + 4096, kMaxFileBytes + 1));  // the file grew
    }
    const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw ConfigError(file + ": cannot read configuration file: " + std::strerror(errno));
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  text.resize(got);
  return parse(text, file);
}

const std::string& ConfigNode::file() const { return doc_->file; }

std::string ConfigNode::where() const {
  return doc_->file + ":" + std::to_string(node_->Mark().line + 1);
}

std::string ConfigNode::key_path(const std::string& key) const {
  if (key.empty()) return path_.empty() ? "(root)" : path_;
  return path_.empty() ? key : path_ + "." + key;
}

bool ConfigNode::is_map() const { return node_->IsMap(); }
bool ConfigNode::is_sequence() const { return node_->IsSequence(); }
bool ConfigNode::is_null() const { return node_->IsNull(); }

bool ConfigNode::has(const std::string& key) const {
  if (!node_->IsMap()) return false;
  // Through a const reference: yaml-cpp's non-const operator[] would insert the key.
  const YAML::Node& self = *node_;
  const YAML::Node v = self[key];
  return v.IsDefined() && !v.IsNull();
}

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> out;
  if (!node_->IsMap()) return out;
  for (const auto& kv : *node_) {
    // YAML allows a list or a mapping as a key ("? [a, b]: 1"); a config key is plain text.
    if (!kv.first.IsScalar()) {
      const auto m = kv.first.Mark();
      throw ConfigError(doc_->file + ":" + std::to_string(m.line >= 0 ? m.line + 1 : 1) + ": " +
                        printable(key_path(""), 200) + ": a key must be plain text, not a list or a mapping");
    }
    out.push_back(kv.first.Scalar());
  }
  return out;
}

std::size_t ConfigNode::line_of(const std::string& key) const {
  if (!key.empty() && node_->IsMap()) {
    for (const auto& kv : *node_) {
      if (kv.first.Scalar() == key) {
        const auto m = kv.second.IsNull() ? kv.first.Mark() : kv.second.Mark();
        if (m.line >= 0) return static_cast<std::size_t>(m.line) + 1;
      }
    }
  }
  const auto m = node_->Mark();
  return m.line >= 0 ? static_cast<std::size_t>(m.line) + 1 : 1;
}

void ConfigNode::fail(const std::string& key, const std::string& what) const {
  // The key path comes from the file (an unknown key is quoted as written).
  throw ConfigError(doc_->file + ":" + std::to_string(line_of(key)) + ": " + printable(key_path(key), 200) + ": " + what);
}

YAML::Node ConfigNode::lookup(const std::string& key) const {
  if (!node_->IsMap()) fail("", "expected a mapping of keys");
  read_keys_->insert(key);
  // Const access never inserts into the YAML tree.
  const YAML::Node& self = *node_;
  YAML::Node v = self[key];
  // A default-constructed YAML::Node is a defined null and tests true; callers test !v.
  if (!v || v.IsNull()) return YAML::Node(YAML::NodeType::Undefined);
  return v;
}

ConfigNode ConfigNode::child(const std::string& key) const {
  auto c = find_child(key);
  if (!c) fail(key, "required section is missing");
  return *c;
}

std::optional<ConfigNode> ConfigNode::find_child(const std::string& key) const {
  YAML::Node v = lookup(key);
  if (!v) return std::nullopt;
  return ConfigNode(doc_, v, key_path(key));
}

std::size_t ConfigNode::size() const {
  if (!node_->IsSequence()) fail("", "expected a list");
  return node_->size();
}

ConfigNode ConfigNode::element(std::size_t i) const {
  if (!node_->IsSequence()) fail("", "expected a list");
  return ConfigNode(doc_, (*node_)[i], path_ + "[" + std::to_string(i) + "]");
}

double ConfigNode::as_number() const {
  if (!node_->IsScalar()) fail("", "expected a number");
  const std::string& s = node_->Scalar();
  double v = 0;
  try {
    std::size_t used = 0;
    v = std::stod(s, &used);
    if (used != s.size()) throw std::invalid_argument(s);
  } catch (const std::exception&) {
    fail("", "expected a number, got '" + printable(s) + "'");
  }
  if (!std::isfinite(v)) fail("", "expected a finite number, got '" + printable(s) + "'");
  return v;
}

std::string ConfigNode::as_text() const {
  if (!node_->IsScalar()) fail("", "expected a text value");
  return node_->Scalar();
}

double ConfigNode::number(const std::string& key, double default_value, double min, double max) const {
  YAML::Node v = lookup(key);
  if (!v) return default_value;
  const double x = ConfigNode(doc_, v, key_path(key)).as_number();
  if (x < min || x > max) fail(key, "value " + format_number(x) + " out of range: must be " + range_text(min, max));
  return x;
}

double ConfigNode::required_number(const std::string& key, double min, double max) const {
  if (!lookup(key)) fail(key, "required number is missing");
  return number(key, 0.0, min, max);
}

template <typename T>
T ConfigNode::whole(const std::string& key, T default_value, T min, T max) const {
  YAML::Node v = lookup(key);
  if (!v) return default_value;
  const ConfigNode value(doc_, v, key_path(key));
  if (!v.IsScalar()) value.fail("", "expected a whole number");
  std::string_view s = v.Scalar();
  auto range = [&](const std::string& shown) {
    const bool low = min == std::numeric_limits<T>::min(), high = max == std::numeric_limits<T>::max();
    fail(key, "value " + shown + " out of range: must be " +
                  (low && high ? "a " + std::to_string(sizeof(T) * 8) + "-bit " +
                                     (std::is_signed_v<T> ? "integer" : "unsigned integer")
                   : low       ? "<= " + std::to_string(max)
                   : high      ? ">= " + std::to_string(min)
                               : "in [" + std::to_string(min) + ", " + std::to_string(max) + "]"));
  };
  // Digits are parsed as an integer, never through a double (2^63 - 1 would round to 2^63).
  std::string_view digits = s;
  const bool negative = !digits.empty() && digits.front() == '-';
  if (!digits.empty() && (digits.front() == '+' || negative)) digits.remove_prefix(1);
  if (!digits.empty() && std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    T x{};
    if (negative && std::is_unsigned_v<T>) {
      if (digits.find_first_not_of('0') != std::string_view::npos) range(printable(s));
    } else if (std::from_chars(negative ? s.data() : digits.data(), s.data() + s.size(), x).ec != std::errc()) {
      range(printable(s));  // all digits, so the only failure is out of range
    }
    if (x < min || x > max) range(std::to_string(x));
    return x;
  }
  // "5.0", "1e3": whole and small enough to be exact in a double.
  const double d = value.as_number();
  if (d != std::floor(d)) fail(key, "expected a whole number, got " + format_number(d));
  constexpr double kExact = 9007199254740992.0;  // 2^53
  if (std::abs(d) > kExact) fail(key, "whole number " + printable(s) + " is too large to be exact: write it in digits");
  if (d < static_cast<double>(std::numeric_limits<T>::min()) || d > static_cast<double>(std::numeric_limits<T>::max()))
    range(format_number(d));
  const T x = static_cast<T>(d);
  if (x < min || x > max) range(std::to_string(x));
  return x;
}

long ConfigNode::integer(const std::string& key, long default_value, long min, long max) const {
  return whole<long>(key, default_value, min, max);
}

std::uint64_t ConfigNode::unsigned_integer(const std::string& key, std::uint64_t default_value, std::uint64_t min,
                                           std::uint64_t max) const {
  return whole<std::uint64_t>(key, default_value, min, max);
}

bool ConfigNode::boolean(const std::string& key, bool default_value) const {
  YAML::Node v = lookup(key);
  if (!v) return default_value;
  if (!v.IsScalar()) fail(key, "expected true or false");
  const std::string& s = v.Scalar();
  if (s == "true" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "no" || s == "off") return false;
  fail(key, "expected true or false, got '" + printable(s) + "'");
}

std::string ConfigNode::text(const std::string& key, const std::string& default_value) const {
  YAML::Node v = lookup(key);
  if (!v) return default_value;
  if (!v.IsScalar()) fail(key, "expected a text value");
  return v.Scalar();
}

std::string ConfigNode::required_text(const std::string& key) const {
  if (!lookup(key)) fail(key, "required value is missing");
  return text(key, "");
}

std::string ConfigNode::choice(const std::string& key, const std::string& default_value,
                               const std::vector<std::string>& allowed) const {
  const std::string v = text(key, default_value);
  if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    fail(key, "'" + printable(v) + "' is not one of: " + list);
  }
  return v;
}

std::vector<double> ConfigNode::numbers(const std::string& key, std::size_t expected_size) const {
  YAML::Node v = lookup(key);
  if (!v) fail(key, "required list of numbers is missing");
  if (!v.IsSequence()) fail(key, "expected a list of numbers");
  ConfigNode list(doc_, v, key_path(key));
  if (expected_size != 0 && list.size() != expected_size)
    fail(key, "expected " + std::to_string(expected_size) + " numbers, got " + std::to_string(list.size()));
  std::vector<double> out;
  for (std::size_t i = 0; i < list.size(); ++i) out.push_back(list.element(i).as_number());
  return out;
}

std::vector<std::string> ConfigNode::texts(const std::string& key) const {
  YAML::Node v = lookup(key);
  if (!v) return {};
  if (!v.IsSequence()) fail(key, "expected a list");
  ConfigNode list(doc_, v, key_path(key));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < list.size(); ++i) out.push_back(list.element(i).as_text());
  return out;
}

void ConfigNode::reject_unknown_keys() const {
  if (!node_->IsMap()) return;
  for (const auto& kv : *node_) {
    const std::string k = kv.first.Scalar();
    if (!read_keys_->count(k)) fail(k, "unknown key");
  }
}

}  // namespace pdrnav
