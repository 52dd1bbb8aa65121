#include "pdrnav/plot/svg_document.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace pdrnav::plot {

SvgDocument::SvgDocument(double width, double height) {
  const std::string w = number(width);
  const std::string h = number(height);
  out_ = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  start_tag("svg", {{"xmlns", "http://www.w3.org/2000/svg"},
                    {"width", w},
                    {"height", h},
                    {"viewBox", "0 0 " + w + " " + h},
                    {"font-family", "DejaVu Sans, Helvetica, Arial, sans-serif"}});
  out_ += ">\n";
  open_.emplace_back("svg");
}

void SvgDocument::indent() { out_.append(2 * open_.size(), ' '); }

void SvgDocument::start_tag(std::string_view tag, const Attributes& attributes) {
  if (finished_) throw std::logic_error("SvgDocument: written after finish()");
  indent();
  out_ += '<';
  out_ += tag;
  for (const auto& [name, value] : attributes) {
    out_ += ' ';
    out_ += name;
    out_ += "=\"";
    out_ += escape(value);
    out_ += '"';
  }
}

void SvgDocument::open(std::string_view tag, const Attributes& attributes) {
  start_tag(tag, attributes);
  out_ += ">\n";
  open_.emplace_back(tag);
}

void SvgDocument::close() {
  // The root is closed by finish() alone.
  if (finished_ || open_.size() < 2) throw std::logic_error("SvgDocument: close() without an open element");
  const std::string tag = std::move(open_.back());
  open_.pop_back();
  indent();
  out_ += "</" + tag + ">\n";
}

void SvgDocument::element(std::string_view tag, const Attributes& attributes) {
  start_tag(tag, attributes);
  out_ += "/>\n";
}

void SvgDocument::text(std::string_view content, const Attributes& attributes) {
  start_tag("text", attributes);
  out_ += '>';
  out_ += escape(content);
  out_ += "</text>\n";
}

std::string SvgDocument::finish() {
  if (finished_) throw std::logic_error("SvgDocument: finish() called twice");
  while (open_.size() > 1) close();
  open_.clear();
  out_ += "</svg>\n";
  finished_ = true;
  return std::move(out_);
}

std::string SvgDocument::number(double v) {
  if (!std::isfinite(v)) throw std::logic_error("SvgDocument: non-finite coordinate");
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 2);
  if (r.ec != std::errc()) throw std::logic_error("SvgDocument: coordinate out of range");
  std::string s(buf, r.ptr);
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  if (s == "-0") s.assign(1, '0');
  return s;
}

std::string SvgDocument::points(const std::vector<SvgPoint>& pts) {
  std::string s;
  s.reserve(pts.size() * 14);
  for (const auto& p : pts) {
    if (!s.empty()) s += ' ';
    s += number(p.x);
    s += ',';
    s += number(p.y);
  }
  return s;
}

namespace {

// Length of the well-formed UTF-8 sequence at s[i], 0 if it is not one (overlong forms,
// surrogates and code points past U+10FFFF included).
std::size_t utf8_length(std::string_view s, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned>(static_cast<unsigned char>(s[k])); };
  const unsigned c = byte(i);
  const std::size_t n = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : 2;
  if (c < 0xC2 || c > 0xF4 || i + n > s.size()) return 0;
  unsigned lo = 0x80, hi = 0xBF;  // the second byte's range
  if (c == 0xE0) lo = 0xA0;
  if (c == 0xED) hi = 0x9F;
  if (c == 0xF0) lo = 0x90;
  if (c == 0xF4) hi = 0x8F;
  if (byte(i + 1) < lo || byte(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if ((byte(i + k) & 0xC0) != 0x80) return 0;
  return n;
}

}  // namespace

std::string SvgDocument::escape(std::string_view s) {
  std::string r;
  r.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    // File names are bytes; the document must be UTF-8.
    if (static_cast<unsigned char>(c) >= 0x80) {
      const std::size_t n = utf8_length(s, i);
      if (n == 0) {
        r += "\xEF\xBF\xBD";  // U+FFFD
      } else {
        r.append(s.substr(i, n));
        i += n - 1;
      }
      continue;
    }
    switch (c) {
      case '&': r += "&amp;"; break;
      case '<': r += "&lt;"; break;
      case '>': r += "&gt;"; break;
      case '"': r += "&quot;"; break;
      case '\'': r += "&apos;"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') {
          r += "\xEF\xBF\xBD";  // U+FFFD: XML 1.0 has no way to write these
        } else {
          r += c;
        }
    }
  }
  return r;
}

}  // namespace pdrnav::plot
