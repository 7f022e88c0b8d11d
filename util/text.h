// Text at the edges: JSON string literals, UTF-8 checks, error-message quoting and the one number
// syntax of the project's input files. Used by every reader and writer; depends on nothing.
#pragma once

#include <cstddef>
#include <string>

namespace mvrp {

// A JSON string literal, valid JSON for any bytes: quotes, backslashes, control characters and
// DEL escaped; bytes that are not UTF-8 become U+FFFD.
std::string JsonString(const std::string& s);

// A value as an error message shows it: at most `max_chars` characters (then "...(N bytes)"),
// control, DEL and non-UTF-8 bytes written as \xHH, so that no message carries terminal escapes
// or megabytes of one cell.
std::string ShownText(const std::string& raw, size_t max_chars = 60);

// True when `s` is well-formed UTF-8 (no overlong forms, surrogates or code points past U+10FFFF).
bool IsUtf8(const std::string& s);

// The one number syntax of scene files and trajectory CSVs: optional sign, decimal digits with an
// optional fraction and exponent (1, -2.5, .5, 3e-2). No hex, inf, nan, or surrounding spaces.
bool ParseDecimal(const std::string& text, double* value);

// A CSV field as RFC 4180 writes it: the text itself, or, when it holds a comma, a double quote,
// CR or LF, the text in double quotes with each double quote doubled.
std::string CsvField(const std::string& text);

// The text with its line breaks replaced by spaces (errors are one line).
std::string OneLine(std::string text);

}  // namespace mvrp
