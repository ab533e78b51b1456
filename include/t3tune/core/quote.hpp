// Quoting user input inside an error message: whatever a file or an argument holds, the message stays one
// printable line of bounded length (no control bytes or terminal escapes reach the terminal).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace t3tune {

// 'text' in single quotes. Printable ASCII is kept (a quote or backslash is escaped with '\'); \n, \r and \t
// are written as such; every other byte (control bytes, ESC, DEL, bytes >= 0x80) as \xNN. Beyond
// `max_bytes` input bytes the rest is dropped and "... (N bytes)" says how long the input was.
std::string QuoteForMessage(std::string_view text, std::size_t max_bytes = 64);

// A key for a dotted path in a message: the key itself when it is at most 64 printable bytes without quotes,
// spaces or backslashes (the usual case, so "scenario.t_final" stays readable), else QuoteForMessage(key).
std::string KeyForMessage(std::string_view key);

// The same escaping and truncation without the quotes, and backslashes kept as they are: the last guard on a
// whole message (which may already hold quoted input) before it reaches the terminal.
std::string EscapeForMessage(std::string_view text, std::size_t max_bytes = 300);

}  // namespace t3tune
