// Small string utilities: concatenation, spelling suggestions, number formatting.
#pragma once

#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace idem {

// cat("a", 1, 'b') == "a1b": stream-formats each argument in turn.
template <class... Args>
std::string cat(const Args&... args) {
  std::ostringstream os;
  os.precision(10);
  (os << ... << args);
  return os.str();
}

// Optimal-string-alignment distance (Levenshtein plus adjacent transposition).
int edit_distance(std::string_view a, std::string_view b);

// The candidate closest to `word`, or "" when none is close enough to be a plausible typo
// (distance at most max(1, |word|/3), or one is a prefix of the other). Ties go to the first.
std::string closest_match(std::string_view word, const std::vector<std::string>& candidates);

// "; did you mean 'x'?" when a close candidate exists, else "".
std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates);

// "a, b, c" from a list.
std::string join(const std::vector<std::string>& items, std::string_view separator = ", ");

std::vector<std::string> split(std::string_view text, char separator);

std::string trim(std::string_view text);

// Seconds as "1:02:03" or "4:05" or "12.3 s".
std::string format_duration(double seconds);

// A number with SI-like suffix: 1234567 -> "1.23M".
std::string format_count(double value);

// A size in bytes: "41.2 GB", "512.0 MB", "3.0 kB" (decimal units).
std::string format_bytes(double bytes);

bool starts_with(std::string_view text, std::string_view prefix);
bool ends_with(std::string_view text, std::string_view suffix);

}  // namespace idem
