#include "t3tune/core/quote.hpp"

#include <cstdio>

namespace t3tune {
namespace {

// Appends the escaped first `max_bytes` of text to *out (`quoting`: a quote or backslash gets a '\' so the
// quoted text is unambiguous); returns the truncation note ("" when complete).
std::string Escape(std::string_view text, std::size_t max_bytes, bool quoting, std::string* out) {
  const std::size_t shown = text.size() < max_bytes ? text.size() : max_bytes;
  for (std::size_t i = 0; i < shown; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      *out += "\\n";
    } else if (c == '\r') {
      *out += "\\r";
    } else if (c == '\t') {
      *out += "\\t";
    } else if (quoting && (c == '\\' || c == '\'')) {
      *out += '\\';
      *out += static_cast<char>(c);
    } else if (c >= 0x20 && c < 0x7f) {
      *out += static_cast<char>(c);
    } else {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      *out += hex;
    }
  }
  return shown < text.size() ? "... (" + std::to_string(text.size()) + " bytes)" : "";
}

}  // namespace

std::string QuoteForMessage(std::string_view text, std::size_t max_bytes) {
  std::string out = "'";
  const std::string note = Escape(text, max_bytes, true, &out);
  return out + "'" + note;
}

std::string KeyForMessage(std::string_view key) {
  constexpr std::size_t kMaxPlainKey = 64;
  bool plain = !key.empty() && key.size() <= kMaxPlainKey;
  for (const char c : key) plain = plain && c > 0x20 && c < 0x7f && c != '\'' && c != '\\';
  return plain ? std::string(key) : QuoteForMessage(key);
}

std::string EscapeForMessage(std::string_view text, std::size_t max_bytes) {
  std::string out;
  const std::string note = Escape(text, max_bytes, false, &out);
  return out + note;
}

}  // namespace t3tune
