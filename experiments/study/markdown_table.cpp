#include "experiments/study/markdown_table.h"

#include <stdexcept>
#include <utility>

namespace zdepth {

std::string EscapeCell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') {
      out += "\\|";
    } else if (c == '\n' || c == '\r') {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out;
}

MarkdownTable::MarkdownTable(std::vector<Column> columns) : columns_(std::move(columns)) {
  if (columns_.empty()) throw std::invalid_argument("a Markdown table needs at least one column");
}

void MarkdownTable::AddRow(const std::vector<std::string>& cells) {
  if (cells.size() != columns_.size())
    throw std::invalid_argument("a row of " + std::to_string(cells.size()) + " cells in a table of " +
                                std::to_string(columns_.size()) + " columns");
  rows_.push_back(cells);
}

void MarkdownTable::Write(std::ostream& out) const {
  out << "|";
  for (const Column& c : columns_) out << " " << EscapeCell(c.title) << " |";
  out << "\n|";
  for (const Column& c : columns_) out << (c.align == Align::kRight ? "---:|" : "---|");
  out << "\n";
  for (const std::vector<std::string>& row : rows_) {
    out << "|";
    for (const std::string& cell : row) out << " " << EscapeCell(cell) << " |";
    out << "\n";
  }
  out << "\n";
}

}  // namespace zdepth
