#include "pdrnav/common/json_writer.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <stdexcept>

namespace pdrnav {

namespace {
template <typename... Args>
std::string to_text(Args... args) {
  std::array<char, 64> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), args...);
  if (ec != std::errc{}) throw std::logic_error("JsonWriter: number does not fit");
  return std::string(buf.data(), end);
}
}  // namespace

std::string JsonWriter::quote(std::string_view s) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string q;
  q.reserve(s.size() + 2);
  q += '"';
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    switch (c) {
      case '"': q += "\\\""; break;
      case '\\': q += "\\\\"; break;
      case '\b': q += "\\b"; break;
      case '\f': q += "\\f"; break;
      case '\n': q += "\\n"; break;
      case '\r': q += "\\r"; break;
      case '\t': q += "\\t"; break;
      default:
        if (u < 0x20 || u == 0x7f) {  // JSON forbids raw control characters; DEL for safety
          q += "\\u00";
          q += kHex[u >> 4];
          q += kHex[u & 0xf];
        } else {
          q += c;  // UTF-8 bytes pass through
        }
    }
  }
  q += '"';
  return q;
}

void JsonWriter::before_value() {
  if (done_) throw std::logic_error("JsonWriter: more than one top-level value");
  if (!stack_.empty() && stack_.back() == Scope::object) {
    if (!have_key_) throw std::logic_error("JsonWriter: value in an object without a key");
    have_key_ = false;
    return;  // key() already wrote the separator
  }
  if (!stack_.empty()) {
    if (!first_in_scope_) out_ += ',';
    first_in_scope_ = false;
  }
}

void JsonWriter::raw(std::string_view text) {
  before_value();
  out_ += text;
  if (stack_.empty()) done_ = true;
}

JsonWriter& JsonWriter::begin_object() {
  before_value();
  out_ += '{';
  stack_.push_back(Scope::object);
  first_in_scope_ = true;
  return *this;
}

JsonWriter& JsonWriter::begin_array() {
  before_value();
  out_ += '[';
  stack_.push_back(Scope::array);
  first_in_scope_ = true;
  return *this;
}

JsonWriter& JsonWriter::end_object() {
  if (stack_.empty() || stack_.back() != Scope::object || have_key_) {
    throw std::logic_error("JsonWriter: end_object without a matching begin_object");
  }
  out_ += '}';
  stack_.pop_back();
  first_in_scope_ = false;  // the closed container was a value of its parent
  if (stack_.empty()) done_ = true;
  return *this;
}

JsonWriter& JsonWriter::end_array() {
  if (stack_.empty() || stack_.back() != Scope::array) {
    throw std::logic_error("JsonWriter: end_array without a matching begin_array");
  }
  out_ += ']';
  stack_.pop_back();
  first_in_scope_ = false;
  if (stack_.empty()) done_ = true;
  return *this;
}

JsonWriter& JsonWriter::key(std::string_view name) {
  if (stack_.empty() || stack_.back() != Scope::object || have_key_) {
    throw std::logic_error("JsonWriter: key outside an object or two keys in a row");
  }
  if (!first_in_scope_) out_ += ',';
  first_in_scope_ = false;
  out_ += quote(name);
  out_ += ':';
  have_key_ = true;
  return *this;
}

JsonWriter& JsonWriter::value(std::string_view s) {
  raw(quote(s));
  return *this;
}

JsonWriter& JsonWriter::value(bool b) {
  raw(b ? "true" : "false");
  return *this;
}

JsonWriter& JsonWriter::value(double d) {
  raw(std::isfinite(d) ? to_text(d) : std::string("null"));
  return *this;
}

JsonWriter& JsonWriter::fixed(double d, int decimals) {
  if (decimals < 0 || decimals > 17) throw std::logic_error("JsonWriter: decimals out of range");
  if (!std::isfinite(d)) return null();
  // Very large magnitudes would not fit the buffer in fixed notation; they are not
  // "values shown to people" anyway, so fall back to the shortest form.
  if (std::fabs(d) >= 1e30) return value(d);
  raw(to_text(d, std::chars_format::fixed, decimals));
  return *this;
}

JsonWriter& JsonWriter::null() {
  raw("null");
  return *this;
}

JsonWriter& JsonWriter::integer(std::int64_t i) {
  raw(to_text(i));
  return *this;
}

JsonWriter& JsonWriter::unsigned_integer(std::uint64_t i) {
  raw(to_text(i));
  return *this;
}

const std::string& JsonWriter::str() const {
  if (!done_ || !stack_.empty()) throw std::logic_error("JsonWriter: document is not complete");
  return out_;
}

}  // namespace pdrnav
