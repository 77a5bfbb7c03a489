#pragma once
// The table model and its LaTeX writer. Experiments fill a Table with numbers; formatting (booktabs,
// bold best, underlined second, ties sharing the mark, arrows next to metric names) lives here.
#include <optional>
#include <string>
#include <vector>

namespace pr {

enum class Direction { none, higher, lower };  // ↑ larger is better, ↓ smaller is better

// How a cell is emphasised: best is bold (\best{}), second underlined (\second{}), as in the paper.
enum class Mark { none, best, second };

// How a column is typeset; modules name a kind, the writer chooses the LaTeX column spec.
enum class ColumnKind {
  raw,               // `align` is written verbatim (older modules; prefer a named kind)
  label,             // short left-aligned words: l
  centered,          // numbers and short centred words: c
  paragraph,         // wrapped justified text `width` of the line wide: p{0.30\linewidth}
  ragged_paragraph,  // wrapped text, ragged right: >{\raggedright\arraybackslash}p{0.30\linewidth}
};

// One number inside a cell, e.g. the "0.360" of "0.360 / 0.530", or "0.349 ± 0.009".
struct CellValue {
  std::optional<double> value;   // empty → `text` is printed (e.g. "n/a", "synthetic")
  std::optional<double> spread;  // printed as " $\pm$ s" after the value
  int decimals = 3;
  bool scientific = false;  // 5.08e+04 style
  bool show_sign = false;   // +0.115
  // Printed when value is empty; with a value, a label after it, outside its mark and colour
  // (" best" in "\\best{0.377} best").
  std::string text;
  std::string color;         // optional \textcolor{<color>}{...}
  bool percent = false;      // value (and spread) is a fraction, printed as 100 × value with a % sign
  std::optional<Mark> mark;  // set by the module (Table::mark): replaces the column's ranking here
};

struct Cell {
  std::vector<CellValue> parts;  // joined by `separator`
  std::string separator = " / ";
  static Cell text(std::string s);
  static Cell number(double v, int decimals = 3);
  static Cell percent(double fraction, int decimals = 1);  // 0.123 → "12.3\%"
  // Numbers each followed by its label, "0.361 clean; 0.377 best" ({{0.361, "clean"}, {0.377, "best"}}).
  static Cell labelled(const std::vector<std::pair<double, std::string>>& values, std::string separator,
                       int decimals = 3);
};

// A column header: plain text, or a prefix plus metric names each followed by its arrow,
// e.g. {prefix "FAUST-Reg", metrics {{"mAP", higher}, {"top-1", higher}}} →
// "FAUST-Reg mAP$\uparrow$/top-1$\uparrow$".
// Headers are plain text: the writer escapes %, _, &, # ("hit@10%" is fine); $...$ passes through.
struct Column {
  std::string prefix;
  std::vector<std::pair<std::string, Direction>> metrics;
  std::string align = "c";  // the LaTeX spec when kind is raw (l, c, r, p{...})
  bool ranked = true;       // bold/underline within each rank group
  // Direction of part p of this column's cells: metrics[p].second (or none).
  ColumnKind kind = ColumnKind::raw;
  double width = 0;          // paragraph kinds: fraction of \linewidth, two decimals (0.30)
  bool math_header = false;  // prefix is a math symbol: $k$ in LaTeX, k on the terminal

  static Column label(std::string header);       // names and words, left-aligned, not ranked
  static Column centered(std::string header);    // counts, yes/no, short labels, not ranked
  static Column math_label(std::string symbol);  // centred, not ranked, header set as $symbol$
  // Values ranked by `direction` within each rank group (unless ranked = false), header "name ↑".
  static Column metric(std::string name, Direction direction, bool ranked = true);
  static Column paragraph(std::string header, double width);         // justified
  static Column ragged_paragraph(std::string header, double width);  // ragged right
};

struct Row {
  std::vector<Cell> cells;
  std::string rank_group;  // rows with the same group are ranked together ("" = one group)
};

enum class FontSize { normal, small, footnotesize };

struct Table {
  std::string label;  // "tab:fair-vlad"
  std::string caption;
  FontSize size = FontSize::small;
  std::vector<Column> columns;
  std::vector<Row> rows;
  std::vector<int> midrule_after;  // extra \midrule after these row indices
  bool rank_across_rows = false;   // rank the ranked columns of each row instead of each column
  std::vector<std::string> notes;  // emitted as % comment lines under the header
  bool flush_sides = false;  // no padding outside the outer columns (@{}): paragraph widths fill the line

  // Marks part `part` of cell (row, column) by hand, for what the column ranking does not cover
  // (e.g. the larger of two values quoted in one text cell). Throws InvalidInputError naming the
  // table if that cell or part does not exist yet.
  void mark(std::size_t row, std::size_t column, Mark emphasis, std::size_t part = 0);
};

struct TexHeader {
  std::string program_version;
  std::string commit;
  bool dirty = false;
  std::string config_path;
  std::string config_hash;
  std::vector<std::string> lines;  // extra comment lines (dataset provenance, "synthetic: ...")
};

// A number as a number cell prints it (fixed decimals, never -0.000), for text cells that quote
// computed values (tab:mechanism-probes, tab:negative-insights) so both spellings agree.
std::string format_number(double value, int decimals = 3, bool show_sign = false);
// A fraction as a percentage for text cells, "12.3%" (the writer escapes the % in LaTeX).
std::string format_percent(double fraction, int decimals = 1);
// Quantities quoted in running text (the prose cells of tab:mechanism-probes) are set as inline math:
// inline_math("k=4") is "$k=4$", inline_number(0.36) "$0.360$", inline_percent(0.478) "$47.8%$" (the
// writer escapes that % in LaTeX, inside math too).
std::string inline_math(const std::string& expression);
std::string inline_number(double value, int decimals = 3, bool show_sign = false);
std::string inline_percent(double fraction, int decimals = 1);

// Ranking: for every ranked column and every part p with a direction, among rows of one rank
// group, the best displayed value (after rounding to the printed decimals) is bold and the
// second-best underlined; equal displayed values share the mark. Groups with < 2 numeric
// entries are not marked.
std::string render_latex(const Table& table, const TexHeader& header);
// Plain-text rendering for the terminal (same content, no marks, aligned columns).
std::string render_text(const Table& table);

}  // namespace pr
