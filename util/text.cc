#include "util/text.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace mvrp {

namespace {

// Length of the well-formed UTF-8 sequence at s[i] (1 to 4), or 0 when it is not one.
size_t Utf8At(const std::string& s, size_t i) {
  const auto b = [&](size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  if (c < 0x80) return 1;
  size_t n;
  unsigned lo = 0x80, hi = 0xBF;  // the allowed range of the second byte
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) lo = 0xA0;  // overlong
    if (c == 0xED) hi = 0x9F;  // surrogates
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) lo = 0x90;  // overlong
    if (c == 0xF4) hi = 0x8F;  // past U+10FFFF
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  if (b(i + 1) < lo || b(i + 1) > hi) return 0;
  for (size_t k = 2; k < n; ++k)
    if (b(i + k) < 0x80 || b(i + k) > 0xBF) return 0;
  return n;
}

}  // namespace

bool IsUtf8(const std::string& s) {
  for (size_t i = 0; i < s.size();) {
    const size_t n = Utf8At(s, i);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

std::string ShownText(const std::string& raw, size_t max_chars) {
  std::string o;
  size_t chars = 0, i = 0;
  for (; i < raw.size() && chars < max_chars; ++chars) {
    const auto c = static_cast<unsigned char>(raw[i]);
    const size_t n = Utf8At(raw, i);
    if (n == 0 || c < 0x20 || c == 0x7f || c == '\\') {
      char b[8];
      if (c == '\\')
        std::snprintf(b, sizeof b, "\\\\");
      else
        std::snprintf(b, sizeof b, "\\x%02x", c);
      o += b;
      ++i;
    } else {
      o.append(raw, i, n);
      i += n;
    }
  }
  if (i < raw.size()) o += "...(" + std::to_string(raw.size()) + " bytes)";
  return o;
}

bool ParseDecimal(const std::string& t, double* value) {
  size_t i = 0;
  const auto digits = [&]() {
    const size_t a = i;
    while (i < t.size() && t[i] >= '0' && t[i] <= '9') ++i;
    return i - a;
  };
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
  size_t mantissa = digits();
  if (i < t.size() && t[i] == '.') {
    ++i;
    mantissa += digits();
  }
  if (mantissa == 0) return false;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  if (i != t.size()) return false;
  // The syntax above is a subset of strtod's in the C locale (the program never changes it).
  const double v = std::strtod(t.c_str(), nullptr);
  if (!std::isfinite(v)) return false;  // 1e999
  *value = v;
  return true;
}

std::string JsonString(const std::string& s) {
  std::string o = "\"";
  for (size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    const size_t n = Utf8At(s, i);
    if (n == 0) {
      o += "\\ufffd";  // not UTF-8: the replacement character
      ++i;
    } else if (c == '"' || c == '\\') {
      o += '\\';
      o += static_cast<char>(c);
      ++i;
    } else if (c < 0x20 || c == 0x7f) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
      ++i;
    } else {
      o.append(s, i, n);
      i += n;
    }
  }
  return o + "\"";
}

std::string OneLine(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace mvrp
