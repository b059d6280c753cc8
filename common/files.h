#pragma once
/// @file
/// Output-file helpers: atomic replacement (write to "name.tmp", then rename) so that a run that
/// stops never leaves a half-written result file, and a CSV time-series writer.

#include <fstream>
#include <string>
#include <vector>

namespace caisson {

/// Writes `content` to `path` atomically (temporary file + rename).
void write_file_atomically(const std::string& path, const std::string& content);

/// A CSV file with a fixed header; every row is flushed so that a stopped run keeps its rows.
class CsvWriter {
public:
  CsvWriter() = default;
  /// Creates (truncates) `path` and writes the header row.
  CsvWriter(const std::string& path, const std::vector<std::string>& columns);
  /// Re-opens `path` for appending after a restart, keeping the rows up to `last_time` (first
  /// column) and dropping later ones; checks that the header matches.
  static CsvWriter append_after(const std::string& path, const std::vector<std::string>& columns,
                                double last_time);

  /// Writes one row of already formatted cells (see format_real); one cell per column.
  void row(const std::vector<std::string>& cells);
  const std::vector<std::string>& columns() const { return columns_; }
  bool is_open() const { return out_.is_open(); }

private:
  std::ofstream out_;
  std::vector<std::string> columns_;
};

} // namespace caisson
