#include "mfv/verify/references/published.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/file.hpp"
#include "mfv/core/format.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace mfv::verify {

namespace {

/// Splits one CSV line; cells may be double-quoted (for notes containing commas).
std::vector<std::string> split_csv(const std::string& line, const std::string& source, long number) {
  std::vector<std::string> cells;
  std::string cur;
  bool quoted = false, was_quoted = false;
  for (std::size_t k = 0; k < line.size(); ++k) {
    const char c = line[k];
    if (quoted) {
      if (c == '"' && k + 1 < line.size() && line[k + 1] == '"') {
        cur += '"';
        ++k;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"' && trim(cur).empty()) {
      quoted = was_quoted = true;
      cur.clear();
    } else if (c == ',') {
      cells.push_back(was_quoted ? cur : std::string(trim(cur)));
      cur.clear();
      was_quoted = false;
    } else {
      cur += c;
    }
  }
  if (quoted) throw InputError::at(source, number, "", "unterminated quoted cell");
  cells.push_back(was_quoted ? cur : std::string(trim(cur)));
  return cells;
}

int count_decimals(const std::string& text) {
  const auto dot = text.find('.');
  return dot == std::string::npos ? 0 : static_cast<int>(text.size() - dot - 1);
}

}  // namespace

std::vector<PublishedValue> load_published(const std::string& path) {
  const std::string content = read_file(path);
  std::istringstream in(content);
  std::string line;
  long number = 0;
  std::vector<std::string> header;
  std::vector<PublishedValue> out;
  const std::vector<std::string> expected{"table", "row", "quantity", "column", "decimals", "text", "note"};
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto body = trim(line);
    if (body.empty() || body.front() == '#') continue;
    auto cells = split_csv(line, path, number);
    if (header.empty()) {
      header = cells;
      if (header != expected)
        throw InputError::at(path, number, "", "header must be table,row,quantity,column,decimals,text,note");
      continue;
    }
    if (cells.size() != expected.size())
      throw InputError::at(path, number, "", "expected 7 cells, found " + std::to_string(cells.size()));
    PublishedValue p;
    p.source = path;
    p.line = number;
    const auto table = parse_integer(cells[0]);
    if (!table || *table < 1) throw InputError::at(path, number, "table", "expected a table number");
    p.table = static_cast<int>(*table);
    p.row = cells[1];
    p.quantity = cells[2];
    p.column = cells[3];
    if (p.quantity != "function" && p.quantity != "derivative")
      throw InputError::at(path, number, "quantity", "expected 'function' or 'derivative'");
    const auto decimals = parse_integer(cells[4]);
    if (!decimals || *decimals < 0 || *decimals > 12)
      throw InputError::at(path, number, "decimals", "expected a digit count between 0 and 12");
    p.decimals = static_cast<int>(*decimals);
    p.text = cells[5];
    p.note = cells[6];
    const auto v = parse_number<long double>(p.text);
    if (!v) throw InputError::at(path, number, "text", "not a number: '" + p.text + "'");
    if (count_decimals(p.text) != p.decimals)
      throw InputError::at(path, number, "decimals",
                           "the text '" + p.text + "' has " + std::to_string(count_decimals(p.text)) +
                               " decimals, the decimals column says " + std::to_string(p.decimals));
    p.value = *v;
    out.push_back(p);
  }
  if (out.empty()) throw InputError::at(path, 0, "", "no published values");
  return out;
}

long double half_unit(const PublishedValue& p) { return 0.5L * std::pow(10.0L, -p.decimals); }

bool matches_printed(long double computed, const PublishedValue& p) {
  const long double margin = 64 * std::numeric_limits<long double>::epsilon() * std::fabs(p.value);
  return std::isfinite(computed) && std::fabs(computed - p.value) <= half_unit(p) + margin;
}

bool is_rounding_tie(long double computed, const PublishedValue& p) {
  const long double margin = 64 * std::numeric_limits<long double>::epsilon() * std::fabs(p.value);
  return std::fabs(std::fabs(computed - p.value) - half_unit(p)) <= margin;
}

}  // namespace mfv::verify
