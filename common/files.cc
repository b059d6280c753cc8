#include "common/files.h"

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "common/error.h"
#include "common/parameters.h"

namespace caisson {

void write_file_atomically(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw std::runtime_error("Cannot write '" + tmp + "'.");
    out << content;
    if (!out)
      throw std::runtime_error("Error while writing '" + tmp + "'.");
  }
  std::filesystem::rename(tmp, path);
}

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& columns)
    : out_(path, std::ios::trunc)
    , columns_(columns) {
  if (!out_)
    throw std::runtime_error("Cannot write '" + path + "'.");
  for (std::size_t i = 0; i < columns_.size(); ++i)
    out_ << (i ? "," : "") << columns_[i];
  out_ << '\n' << std::flush;
}

CsvWriter CsvWriter::append_after(const std::string& path, const std::vector<std::string>& columns,
                                  double last_time) {
  std::ifstream in(path);
  std::string header, line, kept;
  if (!in || !std::getline(in, header))
    throw InputError("Restart: cannot read '" + path + "'.");
  std::string expected;
  for (std::size_t i = 0; i < columns.size(); ++i)
    expected += (i ? "," : "") + columns[i];
  if (header != expected)
    throw InputError("Restart: the columns of '" + path + "' differ from this scene's.");
  while (std::getline(in, line)) {
    const double t = std::strtod(line.c_str(), nullptr);
    if (t <= last_time * (1 + 1e-12) + 1e-300)
      kept += line + '\n';
  }
  in.close();
  CsvWriter w;
  w.columns_ = columns;
  w.out_.open(path, std::ios::trunc);
  w.out_ << header << '\n' << kept << std::flush;
  return w;
}

void CsvWriter::row(const std::vector<std::string>& cells) {
  if (cells.size() != columns_.size())
    throw std::logic_error("CsvWriter: row has " + std::to_string(cells.size()) +
                           " cells, header has " + std::to_string(columns_.size()));
  for (std::size_t k = 0; k < cells.size(); ++k)
    out_ << (k ? "," : "") << cells[k];
  out_ << '\n' << std::flush;
}

} // namespace caisson
