#pragma once
// A typed, validating view over one YAML mapping. Every read names the key; every failure
// throws ConfigError "FILE:LINE: key.path: what". Keys that are never read are reported by
// reject_unknown_keys(), so a typo never passes silently.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace pdrnav {

class ConfigNode {
 public:
  static ConfigNode load_file(const std::string& file);
  static ConfigNode parse(const std::string& text, const std::string& origin);

  ConfigNode(const ConfigNode&);
  ConfigNode& operator=(const ConfigNode&);
  ~ConfigNode();

  // Dotted path of this node from the document root ("" at the root), and "FILE:LINE".
  const std::string& path() const { return path_; }
  const std::string& file() const;
  std::string where() const;
  std::string key_path(const std::string& key) const;

  bool is_map() const;
  bool is_sequence() const;
  bool is_null() const;
  bool has(const std::string& key) const;
  std::vector<std::string> keys() const;

  // Sub-sections. child() requires the key; find_child() marks it read and returns nullopt
  // when absent (or null).
  ConfigNode child(const std::string& key) const;
  std::optional<ConfigNode> find_child(const std::string& key) const;
  // Elements of a sequence node.
  std::size_t size() const;
  ConfigNode element(std::size_t i) const;

  // Scalars. The forms with a default treat an absent key as the default.
  double number(const std::string& key, double default_value,
                double min = -std::numeric_limits<double>::infinity(),
                double max = std::numeric_limits<double>::infinity()) const;
  double required_number(const std::string& key,
                         double min = -std::numeric_limits<double>::infinity(),
                         double max = std::numeric_limits<double>::infinity()) const;
  // Integers are parsed from their digits, exact over the whole type ("9223372036854775807"
  // stays itself); a decimal form ("5.0", "1e3") is taken when it is whole and below 2^53.
  long integer(const std::string& key, long default_value,
               long min = std::numeric_limits<long>::min(),
               long max = std::numeric_limits<long>::max()) const;
  std::uint64_t unsigned_integer(const std::string& key, std::uint64_t default_value,
                                 std::uint64_t min = 0,
                                 std::uint64_t max = std::numeric_limits<std::uint64_t>::max()) const;
  bool boolean(const std::string& key, bool default_value) const;
  std::string text(const std::string& key, const std::string& default_value) const;
  std::string required_text(const std::string& key) const;
  // One of a fixed set of words.
  std::string choice(const std::string& key, const std::string& default_value,
                     const std::vector<std::string>& allowed) const;
  std::vector<double> numbers(const std::string& key, std::size_t expected_size) const;
  std::vector<std::string> texts(const std::string& key) const;

  // The scalar value of this node itself (for sequence elements).
  double as_number() const;
  std::string as_text() const;

  // Largest configuration (or profile) file load_file() reads: anything bigger is not a
  // configuration, and yaml-cpp would hold several times its size in memory.
  static constexpr std::size_t kMaxFileBytes = std::size_t(4) << 20;

  // Throws for the first key of this mapping that no accessor has read.
  void reject_unknown_keys() const;
  // Throws ConfigError located at `key` (or at this node when key is empty).
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

 private:
  struct Document;
  ConfigNode(std::shared_ptr<const Document> doc, const YAML::Node& node, std::string path);
  YAML::Node lookup(const std::string& key) const;  // marks read; null node when absent
  std::size_t line_of(const std::string& key) const;
  // The key's value as an integer in [min, max] (signed: min < 0 allowed), exactly.
  template <typename T>
  T whole(const std::string& key, T default_value, T min, T max) const;

  std::shared_ptr<const Document> doc_;
  std::unique_ptr<YAML::Node> node_;
  std::string path_;
  std::shared_ptr<std::set<std::string>> read_keys_;
};

}  // namespace pdrnav
