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
    // Every key checked before anything is written, so a bad one leaves no half header.
    for (const auto& entry : header)
        if (!plain_key(entry.first)) throw std::invalid_argument("CSV header key '" + entry.first + "' is not a plain word");
    for (const auto& [key, value] : header) write_entry(key, value);
    for (std::size_t i = 0; i < columns_.size(); ++i) out_ << (i ? "," : "") << csv_field(columns_[i]);
    out_ << '\n' << std::flush;
}

void CsvWriter::write_entry(const std::string& key, const std::string& value) {
    if (!plain_key(key)) throw std::invalid_argument("CSV header key '" + key + "' is not a plain word");
    out_ << "# " << key << " = " << one_line(value) << '\n' << std::flush;
}

void CsvWriter::write_row(const std::vector<std::string>& fields) {
    if (fields.size() != columns_.size())
        throw std::invalid_argument("CSV row has " + std::to_string(fields.size()) + " fields for " +
                                    std::to_string(columns_.size()) + " columns");
    for (std::size_t i = 0; i < fields.size(); ++i) out_ << (i ? "," : "") << csv_field(fields[i]);
    out_ << '\n' << std::flush;
}

std::vector<std::string> split_csv_line(const std::string& line) {
    std::vector<std::string> fields(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted) {
            if (c != '"') {
                fields.back() += c;
            } else if (i + 1 < line.size() && line[i + 1] == '"') {
                fields.back() += '"';
                ++i;
            } else {
                quoted = false;
            }
        } else if (c == '"') {
            quoted = true;
        } else if (c == ',') {
            fields.emplace_back();
        } else {
            fields.back() += c;
        }
    }
    if (quoted) throw std::invalid_argument("a quoted field is not closed");
    return fields;
}

CsvContents read_csv(std::istream& in, const std::string& source) {
    CsvContents contents;
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
        ++number;
        if (line.empty()) continue;
        try {
            if (line.rfind("# ", 0) == 0) {
                const std::size_t equals = line.find(" = ");
                if (equals != std::string::npos)
                    contents.header.emplace_back(line.substr(2, equals - 2), line.substr(equals + 3));
                continue;
            }
            std::vector<std::string> fields = split_csv_line(line);
            if (contents.columns.empty()) {
                contents.columns = std::move(fields);
            } else if (fields.size() != contents.columns.size()) {
                throw std::invalid_argument(std::to_string(fields.size()) + " fields for " +
                                            std::to_string(contents.columns.size()) + " columns");
            } else {
                contents.rows.push_back(std::move(fields));
            }
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument(source + ": line " + std::to_string(number) + ": " + e.what());
        }
    }
    return contents;
}

}  // namespace phongcl::bench
