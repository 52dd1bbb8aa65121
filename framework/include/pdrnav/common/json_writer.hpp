#pragma once
// A minimal streaming JSON writer for machine-readable command output (no JSON library is a
// dependency). Compact, one line. Numbers go through std::to_chars, so the output never
// depends on the C or C++ locale; NaN and infinities, which JSON cannot represent, become null.
// Strings are expected to be UTF-8 and are passed through except for the escapes JSON requires.
//
//   JsonWriter w;
//   w.begin_object().field("mode", "loop").field("distance_m", 12.5).end_object();
//   w.str();  // {"mode":"loop","distance_m":12.5}
//
// Misuse (a value without a key inside an object, unbalanced end_*, str() on an unfinished
// document) throws std::logic_error: it is a programming error, not bad input.
#include <concepts>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace pdrnav {

class JsonWriter {
 public:
  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  JsonWriter& key(std::string_view name);

  JsonWriter& value(std::string_view s);
  JsonWriter& value(const char* s) { return value(std::string_view(s)); }  // not bool
  JsonWriter& value(const std::string& s) { return value(std::string_view(s)); }
  JsonWriter& value(bool b);
  // Shortest text that reads back to the same double; non-finite -> null.
  JsonWriter& value(double d);
  JsonWriter& value(float f) { return value(static_cast<double>(f)); }
  template <std::integral T>
    requires(!std::same_as<T, bool> && !std::same_as<T, char>)
  JsonWriter& value(T i) {
    if constexpr (std::signed_integral<T>) {
      return integer(static_cast<std::int64_t>(i));
    } else {
      return unsigned_integer(static_cast<std::uint64_t>(i));
    }
  }
  JsonWriter& null();
  // Fixed notation with a given number of decimals, e.g. for values shown to people.
  JsonWriter& fixed(double d, int decimals);

  template <typename T>
  JsonWriter& field(std::string_view name, const T& v) {
    key(name);
    return value(v);
  }

  // The finished document; throws if a container is still open or nothing was written.
  const std::string& str() const;

  // A JSON string literal (with quotes) for s.
  static std::string quote(std::string_view s);

 private:
  enum class Scope { object, array };
  JsonWriter& integer(std::int64_t i);
  JsonWriter& unsigned_integer(std::uint64_t i);
  void before_value();  // separators and structure checks common to every value
  void raw(std::string_view text);

  std::string out_;
  std::vector<Scope> stack_;
  bool first_in_scope_ = true;
  bool have_key_ = false;
  bool done_ = false;  // a complete top-level value was written
};

}  // namespace pdrnav
