#ifndef ZDEPTH_EXPERIMENTS_STUDY_MARKDOWN_TABLE_H_
#define ZDEPTH_EXPERIMENTS_STUDY_MARKDOWN_TABLE_H_

// A GitHub-flavoured Markdown table: a header row, an alignment row (text columns left,
// number columns right) and the rows, each cell with '|' escaped, so that a cell's text can
// never break the table. Every row must have as many cells as the header.

#include <ostream>
#include <string>
#include <vector>

namespace zdepth {

class MarkdownTable {
 public:
  enum class Align { kLeft, kRight };
  struct Column {
    std::string title;
    Align align = Align::kRight;
  };

  explicit MarkdownTable(std::vector<Column> columns);

  // Throws std::invalid_argument unless cells.size() equals the column count.
  void AddRow(const std::vector<std::string>& cells);
  int rows() const { return static_cast<int>(rows_.size()); }

  // The table and one empty line after it.
  void Write(std::ostream& out) const;

 private:
  std::vector<Column> columns_;
  std::vector<std::vector<std::string>> rows_;
};

// The cell text with '|' written as '\|' and line breaks as spaces.
std::string EscapeCell(const std::string& text);

}  // namespace zdepth

#endif  // ZDEPTH_EXPERIMENTS_STUDY_MARKDOWN_TABLE_H_
