// Monotone C1 look-up table (Fritsch-Carlson / PCHIP) and the CSV format the tables are stored in.
#pragma once

#include <iosfwd>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace hsu {

/// Thrown when a table is evaluated outside its abscissa range.
class TableRangeError : public std::out_of_range {
  public:
    using std::out_of_range::out_of_range;
};

/// Thrown for malformed table data (CSV or vectors); the message names the table and line/index.
class TableFormatError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

/// y(x) on strictly increasing knots, piecewise-cubic Hermite with Fritsch-Carlson (PCHIP) slopes:
/// C1, and monotone wherever the data are. Evaluation outside [x.front(), x.back()] throws
/// TableRangeError naming the table, the value and the range.
class LookupTable {
  public:
    /// Throws TableFormatError if fewer than 2 knots, sizes differ, x not strictly increasing or
    /// any value is not finite.
    LookupTable(std::string name, std::vector<double> x, std::vector<double> y,
                std::string xUnit = "", std::string yUnit = "");

    double operator()(double x) const { return evaluate(x); }
    double evaluate(double x) const;
    double derivative(double x) const;  ///< dy/dx of the interpolant
    /// The same table with x and y swapped (y must be strictly increasing).
    LookupTable inverse(std::string name) const;

    const std::string& name() const noexcept { return name_; }
    const std::vector<double>& x() const noexcept { return x_; }
    const std::vector<double>& y() const noexcept { return y_; }
    double xMin() const noexcept { return x_.front(); }
    double xMax() const noexcept { return x_.back(); }
    bool contains(double x) const noexcept { return x >= x_.front() && x <= x_.back(); }
    const std::string& xUnit() const noexcept { return xUnit_; }
    const std::string& yUnit() const noexcept { return yUnit_; }

  private:
    std::size_t interval(double x) const;  // throws TableRangeError
    std::string name_, xUnit_, yUnit_;
    std::vector<double> x_, y_, slope_;
};

/// A CSV table: one header line "name [unit],name [unit],...", then rows of numbers. Lines that
/// start with '#' and empty lines are skipped. The first column must be strictly increasing.
struct CsvTable {
    std::vector<std::string> names;  ///< column names without units
    std::vector<std::string> units;  ///< units ("" if none given)
    std::vector<std::vector<double>> columns;

    std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
    /// Index of the column `name`; throws TableFormatError naming the table if absent.
    std::size_t column(std::string_view name, std::string_view tableName) const;
    /// LookupTable from two named columns.
    LookupTable lookup(std::string_view xName, std::string_view yName, std::string tableName) const;
};

/// Parse CSV text. `source` (file name) is used in error messages, which name the line of any
/// malformed, non-finite, wrong-width or non-increasing row, and too-short input (< minRows rows).
CsvTable parseCsv(std::string_view text, std::string_view source, std::size_t minRows = 2);
CsvTable readCsvFile(const std::string& path, std::size_t minRows = 2);
/// Write with round-trip precision (shortest exact representation, locale independent).
void writeCsv(std::ostream& out, const CsvTable& table, std::string_view comment = "");
void writeCsvFile(const std::string& path, const CsvTable& table, std::string_view comment = "");

}  // namespace hsu
