// Numbers and text as error messages show them: short, exact enough to act on, and never a
// raw byte dump on the user's terminal.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace magellan::hal::io {

// Up to six significant digits, an exponent for very large or small magnitudes: "0.25",
// "1000", "1e+308", "nan". (std::to_string(1e308) has 309 digits.)
std::string short_number(double v);

// value with as many decimals as it takes to tell it from limit (at least `decimals`), so a
// message never says "0.25 m ... keep at least 0.25 m" of 0.2499.
std::string number_beside(double value, double limit, int decimals = 2);

// s as it can be shown on a terminal: control characters, DEL and bytes that are not UTF-8
// as \xNN, cut after max_chars characters with "...".
std::string printable(std::string_view s, std::size_t max_chars = 60);

// The first byte of s that does not belong in a text file (NUL, a control character other
// than tab, newline, carriage return and form feed, or a byte that is not UTF-8), or npos.
std::size_t first_binary_byte(std::string_view s);

}  // namespace magellan::hal::io
