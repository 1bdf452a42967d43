// Benchmarks, results file: CSV with a header block of "# key = value" lines before the columns.
//
// The header block carries what a reader needs to trust the numbers (the machine, its
// measured ceilings); spreadsheet tools skip it as comments (pandas: comment='#'), and
// bench/plot.py reads it back.
#pragma once

#include <istream>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace phongcl::bench {

class CsvWriter {
public:
    // Writes the header block and the column names at once. Keys must be plain words
    // (letters, digits, '_', '.'); values are kept to one line. Throws std::invalid_argument.
    CsvWriter(std::ostream& out, const std::vector<std::pair<std::string, std::string>>& header,
              std::vector<std::string> columns);

    // One field per column, in the columns' order; throws std::invalid_argument otherwise.
    // Flushed at once, so an interrupted sweep keeps every row it finished.
    void write_row(const std::vector<std::string>& fields);

    // A "# key = value" line after the rows, for what is known only at the end of a run (its
    // duration, the load average then); readers take it as one more header entry.
    void write_entry(const std::string& key, const std::string& value);

    const std::vector<std::string>& columns() const { return columns_; }

private:
    std::ostream& out_;
    std::vector<std::string> columns_;
};

// A field quoted as RFC 4180 asks when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& text);

// What a results file holds, read back: the header block, the column names, the rows.
struct CsvContents {
    std::vector<std::pair<std::string, std::string>> header;
    std::vector<std::string> columns;
    std::vector<std::vector<std::string>> rows;
};

// Reads what CsvWriter wrote (fields quoted as csv_field quotes them, one line per row).
// Throws std::invalid_argument naming `source` and the line when a row's field count differs
// from the columns' or a quote is left open.
CsvContents read_csv(std::istream& in, const std::string& source);

// One line's fields, undoing csv_field's quoting; throws std::invalid_argument on an open quote.
std::vector<std::string> split_csv_line(const std::string& line);

// Enough digits to round-trip a double (%.9g is short and exact enough for timings and
// rates); "inf" and "-inf" for infinities, "" for NaN, which means "not measured".
std::string format_number(double value);

}  // namespace phongcl::bench
