// Numbers and CSV lines in output files, one definition for every writer and reader.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace swimcont {

// The shortest text that reads back exactly ("nan", "inf", "-inf" too).
std::string number_text(double v);
// The same appended to out (no string of its own: files of many numbers).
void append_number(std::string& out, double v);
// Six significant digits, for messages.
std::string short_number(double v);
// JSON null for a value that is not finite.
nlohmann::ordered_json number_or_null(double v);
// One CSV line (cells joined by commas, a newline at the end); the files' cells never hold commas.
std::string csv_line(const std::vector<std::string>& cells);
// The cells of one CSV line (a trailing '\r' dropped).
std::vector<std::string> split_csv(std::string_view line);
// A number as number_text writes it (and any other complete decimal number): nullopt when the
// text is not one number from its first character to its last.
std::optional<double> parse_number(std::string_view text);
std::optional<long long> parse_integer(std::string_view text);
// A vector as a JSON list.
std::vector<double> to_vector(const Eigen::VectorXd& v);

}  // namespace swimcont
