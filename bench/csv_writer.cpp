// Benchmarks, results file: the header block, the column row, quoted fields.
#include "bench/csv_writer.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace phongcl::bench {

namespace {

bool plain_key(const std::string& key) {
    if (key.empty()) return false;
    for (char c : key)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.')) return false;
    return true;
}

std::string one_line(std::string text) {
    for (char& c : text)
        if (c == '\n' || c == '\r') c = ' ';
    return text;
}

}  // namespace

std::string csv_field(const std::string& text) {
    if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
    std::string quoted = "\"";
    for (char c : text) {
        if (c == '"') quoted += '"';
        quoted += c;
    }
    return quoted + "\"";
}

std::string format_number(double value) {
    if (std::isnan(value)) return "";
    if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", value);
    return text;
}

CsvWriter::CsvWriter(std::ostream& out, const std::vector<std::pair<std::string, std::string>>& header,
                     std::vector<std::string> columns)
    : out_(out), columns_(std::move(columns)) {
    if (columns_.empty()) throw std::invalid_argument("CSV: no columns");
    for (const auto& [key, value] : header) {
        if (!plain_key(key)) throw std::invalid_argument("CSV header key '" + key + "' is not a plain word");
        out_ << "# " << key << " = " << one_line(value) << '\n';
    }
    for (std::size_t i = 0; i < columns_.size(); ++i) out_ << (i ? "," : "") << csv_field(columns_[i]);
    out_ << '\n' << std::flush;
}

void CsvWriter::write_row(const std::vector<std::string>& fields) {
    if (fields.size() != columns_.size())
        throw std::invalid_argument("CSV row has " + std::to_string(fields.size()) + " fields for " +
                                    std::to_string(columns_.size()) + " columns");
    for (std::size_t i = 0; i < fields.size(); ++i) out_ << (i ? "," : "") << csv_field(fields[i]);
    out_ << '\n' << std::flush;
}

}  // namespace phongcl::bench
