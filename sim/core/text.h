#pragma once
// Text that reaches a result file must be valid UTF-8: JSON cannot hold anything else, and a
// failure found while writing would leave half a result behind. So text is checked where it
// enters: scenario and sweep files, file names, command-line values.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace gearsim {

/// Where `text` stops being UTF-8 text: the offset of the first byte that is not valid UTF-8, or
/// of a control character other than tab, line feed and carriage return (YAML forbids them and
/// no scenario needs one). Empty when the whole text is fine.
std::optional<std::size_t> FirstBadTextByte(const std::string& text);

/// Line and column (from 1; columns in bytes) of the byte at `offset`.
struct TextPosition {
  std::size_t line = 1, column = 1;
};
TextPosition PositionOf(const std::string& text, std::size_t offset);

/// "byte 0xNN is not UTF-8 text (invalid UTF-8 or a control character)" for the byte at `offset`.
std::string BadByteProblem(const std::string& text, std::size_t offset);

/// `text` with each invalid UTF-8 sequence replaced by U+FFFD and each control character by '?':
/// safe to print and to put in a message that may end up in JSON.
std::string Printable(const std::string& text);

/// Throws ConfigError(Printable(text), key, "byte N: ... not UTF-8 text ...") unless `text` is
/// clean; for values without lines of their own (a file name, an option's value).
void RequireText(const std::string& text, const std::string& key);

/// Each line of `text` behind "# " (a report kept as comments on top of a scene it wrote).
std::string Commented(const std::string& text);

/// The fields of `line` between `separator`s ("a,,b" -> a, "", b; "" -> one empty field).
std::vector<std::string> SplitFields(const std::string& line, char separator);

/// One CSV field as RFC 4180 writes it: quoted, its quotes doubled, when it holds a comma or a
/// quote; a line end becomes a space (a record is one line). The one writer of free text (a
/// failure's reason, a verdict) into every CSV gearsim writes.
std::string CsvField(std::string text);
/// The fields of one CSV record of one line, RFC 4180 quoting undone (SplitFields for "a,b").
std::vector<std::string> SplitCsvRecord(const std::string& line);

}  // namespace gearsim
