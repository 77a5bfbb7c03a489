#include "repro/table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "core/errors.h"
#include "repro/build_info.h"

namespace pr {

Cell Cell::text(std::string s) {
  Cell cell;
  CellValue part;
  part.text = std::move(s);
  cell.parts.push_back(std::move(part));
  return cell;
}

Cell Cell::number(double v, int decimals) {
  Cell cell;
  CellValue part;
  part.value = v;
  part.decimals = decimals;
  cell.parts.push_back(std::move(part));
  return cell;
}

Cell Cell::percent(double fraction, int decimals) {
  Cell cell = number(fraction, decimals);
  cell.parts[0].percent = true;
  return cell;
}

Cell Cell::labelled(const std::vector<std::pair<double, std::string>>& values, std::string separator,
                    int decimals) {
  Cell cell;
  for (const auto& [value, label] : values) {
    CellValue part;
    part.value = value;
    part.decimals = decimals;
    part.text = " " + label;
    cell.parts.push_back(std::move(part));
  }
  cell.separator = std::move(separator);
  return cell;
}

namespace {

Column unranked(std::string header, ColumnKind kind) {
  Column column;
  column.prefix = std::move(header);
  column.kind = kind;
  column.ranked = false;
  return column;
}

}  // namespace

Column Column::label(std::string header) { return unranked(std::move(header), ColumnKind::label); }

Column Column::centered(std::string header) { return unranked(std::move(header), ColumnKind::centered); }

Column Column::math_label(std::string symbol) {
  Column column = unranked(std::move(symbol), ColumnKind::centered);
  column.math_header = true;
  return column;
}

Column Column::metric(std::string name, Direction direction, bool ranked) {
  Column column;
  column.metrics = {{std::move(name), direction}};
  column.kind = ColumnKind::centered;
  column.ranked = ranked;
  return column;
}

Column Column::paragraph(std::string header, double width) {
  Column column = unranked(std::move(header), ColumnKind::paragraph);
  column.width = width;
  return column;
}

Column Column::ragged_paragraph(std::string header, double width) {
  Column column = unranked(std::move(header), ColumnKind::ragged_paragraph);
  column.width = width;
  return column;
}

namespace {

std::string table_name(const Table& table) { return table.label.empty() ? "table" : "table " + table.label; }

}  // namespace

void Table::mark(std::size_t row, std::size_t column, Mark emphasis, std::size_t part) {
  const auto where = [&] {
    return table_name(*this) + ": cannot mark row " + std::to_string(row) + " column " +
           std::to_string(column) + " part " + std::to_string(part) + ": ";
  };
  if (row >= rows.size())
    throw InvalidInputError(where() + "the table has " + std::to_string(rows.size()) + " rows");
  std::vector<Cell>& cells = rows[row].cells;
  if (column >= cells.size())
    throw InvalidInputError(where() + "the row has " + std::to_string(cells.size()) + " cells");
  std::vector<CellValue>& parts = cells[column].parts;
  if (part >= parts.size())
    throw InvalidInputError(where() + "the cell has " + std::to_string(parts.size()) + " parts");
  parts[part].mark = emphasis;
}

namespace {

// Escape the LaTeX specials a dataset or method name may carry (faust_reg → faust\_reg), but
// leave math ($...$), already escaped characters and commands alone so callers can pass markup.
// Inside math only _ is kept: a % there would still start a comment, a & end the cell.
std::string escape_latex(const std::string& text) {
  std::string out;
  out.reserve(text.size() + 8);
  bool in_math = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    const bool escaped = i > 0 && text[i - 1] == '\\';
    if (c == '$' && !escaped) in_math = !in_math;
    if (!escaped && (c == '&' || c == '%' || c == '#' || (c == '_' && !in_math))) out += '\\';
    out += c;
  }
  return out;
}

std::string format_fixed_or_scientific(double v, const CellValue& part, bool with_sign) {
  char buffer[64];
  const int decimals = std::clamp(part.decimals, 0, 17);
  if (part.scientific) {
    std::snprintf(buffer, sizeof buffer, with_sign ? "%+.2e" : "%.2e", v);
  } else {
    std::snprintf(buffer, sizeof buffer, with_sign ? "%+.*f" : "%.*f", decimals, v);
  }
  std::string s = buffer;
  // A value that rounds to zero prints as 0.000 (or +0.000), never -0.000.
  if (std::strtod(s.c_str(), nullptr) == 0.0 && !s.empty() && s[0] == '-') {
    s = with_sign ? "+" + s.substr(1) : s.substr(1);
  }
  return s;
}

std::string format_value(const CellValue& part) {
  if (!std::isfinite(*part.value)) {
    return std::isnan(*part.value) ? "nan" : (*part.value > 0 ? "inf" : "-inf");
  }
  return format_fixed_or_scientific(*part.value * (part.percent ? 100.0 : 1.0), part, part.show_sign);
}

}  // namespace

std::string format_number(double value, int decimals, bool show_sign) {
  CellValue part;
  part.value = value;
  part.decimals = decimals;
  part.show_sign = show_sign;
  return format_value(part);
}

std::string format_percent(double fraction, int decimals) {
  return format_number(100.0 * fraction, decimals) + "%";
}

std::string inline_math(const std::string& expression) { return "$" + expression + "$"; }

std::string inline_number(double value, int decimals, bool show_sign) {
  return inline_math(format_number(value, decimals, show_sign));
}

std::string inline_percent(double fraction, int decimals) {
  return inline_math(format_percent(fraction, decimals));
}

namespace {

std::string format_spread(const CellValue& part) {
  if (!std::isfinite(*part.spread)) return std::isnan(*part.spread) ? "nan" : "inf";
  return format_fixed_or_scientific(*part.spread * (part.percent ? 100.0 : 1.0), part, false);
}

// The value a reader sees, which is what ranking compares (0.3601 and 0.3604 tie at 3 decimals).
std::optional<double> displayed_value(const CellValue& part) {
  if (!part.value || !std::isfinite(*part.value)) return std::nullopt;
  return std::strtod(format_value(part).c_str(), nullptr);
}

Direction part_direction(const Column& column, std::size_t part) {
  return part < column.metrics.size() ? column.metrics[part].second : Direction::none;
}

// Two decimals are what the LaTeX spec prints; a width that needs more would silently change.
void validate_width(const std::string& name, std::size_t c, const Column& column) {
  const double hundredths = column.width * 100.0;
  if (!(column.width > 0 && column.width <= 1) || std::abs(hundredths - std::round(hundredths)) > 1e-9) {
    throw InvalidInputError(name + ": column " + std::to_string(c) + " (" + column.prefix +
                            ") is a paragraph of width " + std::to_string(column.width) +
                            ", expected a fraction of the line in (0, 1] with at most two decimals");
  }
}

void validate(const Table& table) {
  const std::string name = table_name(table);
  if (table.columns.empty()) throw InvalidInputError(name + ": no columns");
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    const ColumnKind kind = table.columns[c].kind;
    if (kind == ColumnKind::paragraph || kind == ColumnKind::ragged_paragraph)
      validate_width(name, c, table.columns[c]);
  }
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    if (table.rows[r].cells.size() != table.columns.size()) {
      throw InvalidInputError(name + ": row " + std::to_string(r) + " has " +
                              std::to_string(table.rows[r].cells.size()) + " cells, expected " +
                              std::to_string(table.columns.size()));
    }
  }
  for (const int after : table.midrule_after) {
    if (after < 0 || static_cast<std::size_t>(after) >= table.rows.size()) {
      throw InvalidInputError(name + ": midrule_after index " + std::to_string(after) + " is outside the " +
                              std::to_string(table.rows.size()) + " rows");
    }
  }
}

// marks[(row, column, part)]. Default: per ranked column and directed part, within each rank group
// of rows. With rank_across_rows: per row and part index, among the ranked columns (e.g. the
// fastest method of each dataset row in tab:efficiency).
std::map<std::tuple<std::size_t, std::size_t, std::size_t>, Mark> compute_marks(const Table& table) {
  using Cellref = std::tuple<std::size_t, std::size_t, std::size_t>;  // row, column, part
  std::map<std::string, std::pair<Direction, std::vector<std::pair<Cellref, double>>>> groups;
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    const Column& column = table.columns[c];
    if (!column.ranked) continue;
    for (std::size_t p = 0; p < column.metrics.size(); ++p) {
      const Direction direction = part_direction(column, p);
      if (direction == Direction::none) continue;
      for (std::size_t r = 0; r < table.rows.size(); ++r) {
        const Cell& cell = table.rows[r].cells[c];
        if (p >= cell.parts.size()) continue;
        if (const auto shown = displayed_value(cell.parts[p])) {
          const std::string key = table.rank_across_rows
                                      ? "row " + std::to_string(r) + " part " + std::to_string(p)
                                      : "col " + std::to_string(c) + " part " + std::to_string(p) +
                                            " group " + table.rows[r].rank_group;
          auto& group = groups[key];
          group.first = direction;
          group.second.emplace_back(Cellref{r, c, p}, *shown);
        }
      }
    }
  }
  std::map<Cellref, Mark> marks;
  for (const auto& [key, group] : groups) {
    const auto& [direction, entries] = group;
    if (entries.size() < 2) continue;
    std::set<double> distinct;
    for (const auto& entry : entries) distinct.insert(entry.second);
    std::vector<double> ordered(distinct.begin(), distinct.end());
    if (direction == Direction::higher) std::reverse(ordered.begin(), ordered.end());
    for (const auto& [ref, shown] : entries) {
      if (shown == ordered[0]) {
        marks[ref] = Mark::best;
      } else if (ordered.size() > 1 && shown == ordered[1]) {
        marks[ref] = Mark::second;
      }
    }
  }
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    for (std::size_t c = 0; c < table.rows[r].cells.size(); ++c) {
      const auto& parts = table.rows[r].cells[c].parts;
      for (std::size_t p = 0; p < parts.size(); ++p)
        if (parts[p].mark) marks[{r, c, p}] = *parts[p].mark;
    }
  }
  return marks;
}

std::string arrow(Direction direction, bool latex) {
  switch (direction) {
    case Direction::higher:
      return latex ? "$\\uparrow$" : "↑";
    case Direction::lower:
      return latex ? "$\\downarrow$" : "↓";
    case Direction::none:
      break;
  }
  return "";
}

// "FAUST-Reg mAP$\uparrow$/top-1$\uparrow$"; a single metric keeps the paper's spacing,
// "mAP $\uparrow$".
std::string header_text(const Column& column, bool latex) {
  const auto text = [&](const std::string& s) { return latex ? escape_latex(s) : s; };
  if (column.math_header && column.metrics.empty()) return latex ? "$" + column.prefix + "$" : column.prefix;
  std::string metrics;
  for (std::size_t m = 0; m < column.metrics.size(); ++m) {
    const auto& [name, direction] = column.metrics[m];
    if (m > 0) metrics += "/";
    metrics += text(name);
    if (direction != Direction::none) {
      metrics += (column.metrics.size() == 1 && !name.empty() ? " " : "") + arrow(direction, latex);
    }
  }
  if (column.prefix.empty()) return metrics;
  if (metrics.empty()) return text(column.prefix);
  return text(column.prefix) + " " + metrics;
}

// The number (or, without one, the text) takes the colour and the mark; a label after a number
// stays outside them.
std::string part_latex(const CellValue& part, Mark mark) {
  std::string body, label;
  if (part.value) {
    body = format_value(part);
    if (part.spread) body += " $\\pm$ " + format_spread(part);
    if (part.percent) body += "\\%";
    label = escape_latex(part.text);
  } else {
    body = escape_latex(part.text);
  }
  if (!part.color.empty()) body = "\\textcolor{" + part.color + "}{" + body + "}";
  if (mark == Mark::best) body = "\\best{" + body + "}";
  if (mark == Mark::second) body = "\\second{" + body + "}";
  return body + label;
}

std::string part_text(const CellValue& part) {
  std::string body;
  if (part.value) {
    body = format_value(part);
    if (part.spread) body += " ± " + format_spread(part);
    if (part.percent) body += "%";
  }
  return body + part.text;
}

void append_comment_lines(std::ostringstream& out, const std::string& text) {
  std::istringstream lines(text);
  std::string line;
  bool any = false;
  while (std::getline(lines, line)) {
    out << "% " << line << "\n";
    any = true;
  }
  if (!any) out << "%\n";
}

bool is_text_only(const Cell& cell) {
  return cell.parts.size() == 1 && !cell.parts[0].value && !cell.parts[0].text.empty();
}

bool same_text(const Cell& a, const Cell& b) {
  return is_text_only(b) && a.parts[0].text == b.parts[0].text && a.parts[0].color == b.parts[0].color;
}

std::string width_spec(double width) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "p{%.2f\\linewidth}", width);
  return buffer;
}

std::string column_spec(const Column& column) {
  switch (column.kind) {
    case ColumnKind::label:
      return "l";
    case ColumnKind::centered:
      return "c";
    case ColumnKind::paragraph:
      return width_spec(column.width);
    case ColumnKind::ragged_paragraph:
      return ">{\\raggedright\\arraybackslash}" + width_spec(column.width);
    case ColumnKind::raw:
      break;
  }
  return column.align;
}

// Text columns read left to right on the terminal; numeric (c/r) columns line up on their last digit.
bool left_aligned(const Column& column) {
  switch (column.kind) {
    case ColumnKind::label:
    case ColumnKind::paragraph:
    case ColumnKind::ragged_paragraph:
      return true;
    case ColumnKind::centered:
      return false;
    case ColumnKind::raw:
      break;
  }
  return column.align == "l" || column.align.rfind("p{", 0) == 0;
}

const char* size_command(FontSize size) {
  switch (size) {
    case FontSize::small:
      return "\\small";
    case FontSize::footnotesize:
      return "\\footnotesize";
    case FontSize::normal:
      break;
  }
  return "";
}

std::size_t display_width(const std::string& s) {
  std::size_t width = 0;
  for (const unsigned char c : s) width += (c & 0xC0) != 0x80;  // count UTF-8 code points
  return width;
}

}  // namespace

std::string render_latex(const Table& table, const TexHeader& header) {
  validate(table);
  const auto marks = compute_marks(table);
  std::ostringstream out;
  out << "% Generated by paper_repro "
      << (header.program_version.empty() ? build_info::kVersion : header.program_version) << " (commit "
      << (header.commit.empty() ? "unknown" : header.commit) << ", " << (header.dirty ? "dirty" : "clean")
      << ") from " << (header.config_path.empty() ? "(no config)" : header.config_path);
  if (!header.config_hash.empty()) out << " [config sha256 " << header.config_hash << "]";
  out << "\n";
  for (const auto& line : header.lines) append_comment_lines(out, line);
  for (const auto& note : table.notes) append_comment_lines(out, note);
  // The paper's own macros; \providecommand keeps its definitions when \input into the paper.
  out << "\\providecommand{\\best}[1]{\\textbf{#1}}\n"
      << "\\providecommand{\\second}[1]{\\underline{#1}}\n";
  out << "\\begin{table}[!htbp]\n\\centering\n";
  if (table.size != FontSize::normal) out << size_command(table.size) << "\n";
  if (!table.caption.empty()) out << "\\caption{" << escape_latex(table.caption) << "}\n";
  if (!table.label.empty()) out << "\\label{" << table.label << "}\n";
  out << "\\begin{tabular}{" << (table.flush_sides ? "@{}" : "");
  for (const auto& column : table.columns) out << column_spec(column);
  out << (table.flush_sides ? "@{}" : "") << "}\n\\toprule\n";
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    out << (c > 0 ? " & " : "") << header_text(table.columns[c], true);
  }
  out << " \\\\\n\\midrule\n";
  const std::set<int> extra_rules(table.midrule_after.begin(), table.midrule_after.end());
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const Row& row = table.rows[r];
    for (std::size_t c = 0; c < row.cells.size(); ++c) {
      const Cell& cell = row.cells[c];
      if (c > 0) out << " & ";
      // A run of equal text-only cells ("not available: needs DINOv2 features" in every value
      // column) is written once across them, so the reason does not widen every column.
      std::size_t span = 1;
      while (c > 0 && is_text_only(cell) && c + span < row.cells.size() &&
             same_text(cell, row.cells[c + span]))
        ++span;
      if (span > 1) {
        out << "\\multicolumn{" << span << "}{c}{" << part_latex(cell.parts[0], Mark::none) << "}";
        c += span - 1;
        continue;
      }
      for (std::size_t p = 0; p < cell.parts.size(); ++p) {
        if (p > 0) out << cell.separator;
        const auto mark = marks.find({r, c, p});
        out << part_latex(cell.parts[p], mark == marks.end() ? Mark::none : mark->second);
      }
    }
    out << " \\\\\n";
    if (extra_rules.count(static_cast<int>(r)) && r + 1 < table.rows.size()) out << "\\midrule\n";
  }
  out << "\\bottomrule\n\\end{tabular}\n\\end{table}\n";
  return out.str();
}

std::string render_text(const Table& table) {
  validate(table);
  std::vector<std::vector<std::string>> grid;
  std::vector<std::string> header_row;
  for (const auto& column : table.columns) header_row.push_back(header_text(column, false));
  grid.push_back(header_row);
  for (const auto& row : table.rows) {
    std::vector<std::string> line;
    for (const auto& cell : row.cells) {
      std::string text;
      for (std::size_t p = 0; p < cell.parts.size(); ++p) {
        if (p > 0) text += cell.separator;
        text += part_text(cell.parts[p]);
      }
      line.push_back(text);
    }
    grid.push_back(line);
  }
  std::vector<std::size_t> widths(table.columns.size(), 0);
  for (const auto& line : grid) {
    for (std::size_t c = 0; c < line.size(); ++c) widths[c] = std::max(widths[c], display_width(line[c]));
  }
  const auto rule = [&] {
    std::string s;
    for (std::size_t c = 0; c < widths.size(); ++c) {
      if (c > 0) s += "-+-";
      s += std::string(widths[c], '-');
    }
    return s + "\n";
  };
  const auto format_line = [&](const std::vector<std::string>& line) {
    std::string s;
    for (std::size_t c = 0; c < line.size(); ++c) {
      if (c > 0) s += " | ";
      const std::string pad(widths[c] - display_width(line[c]), ' ');
      s += left_aligned(table.columns[c]) ? line[c] + pad : pad + line[c];
    }
    // Trailing spaces of a left-aligned last column are noise in a terminal.
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s + "\n";
  };
  std::ostringstream out;
  if (!table.label.empty() || !table.caption.empty()) {
    out << table.label << (table.label.empty() || table.caption.empty() ? "" : ": ") << table.caption << "\n";
  }
  out << format_line(grid[0]) << rule();
  const std::set<int> extra_rules(table.midrule_after.begin(), table.midrule_after.end());
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    out << format_line(grid[r + 1]);
    if (extra_rules.count(static_cast<int>(r)) && r + 1 < table.rows.size()) out << rule();
  }
  return out.str();
}

}  // namespace pr
