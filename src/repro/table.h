#pragma once
// The table model and its LaTeX writer. Experiments fill a Table with numbers; formatting (booktabs,
// bold best, underlined second, ties sharing the mark, arrows next to metric names) lives here.
#include <optional>
#include <string>
#include <vector>

namespace pr {

enum class Direction { none, higher, lower };  // ↑ larger is better, ↓ smaller is better

// One number inside a cell, e.g. the "0.360" of "0.360 / 0.530", or "0.349 ± 0.009".
struct CellValue {
  std::optional<double> value;   // empty → `text` is printed (e.g. "n/a", "synthetic")
  std::optional<double> spread;  // printed as " $\pm$ s" after the value
  int decimals = 3;
  bool scientific = false;       // 5.08e+04 style
  bool show_sign = false;        // +0.115
  std::string text;              // used when value is empty; also a suffix like " clean" if set with value
  std::string color;             // optional \textcolor{<color>}{...}
};

struct Cell {
  std::vector<CellValue> parts;  // joined by `separator`
  std::string separator = " / ";
  static Cell text(std::string s);
  static Cell number(double v, int decimals = 3);
};

// A column header: plain text, or a prefix plus metric names each followed by its arrow,
// e.g. {prefix "FAUST-Reg", metrics {{"mAP", higher}, {"top-1", higher}}} →
// "FAUST-Reg mAP$\uparrow$/top-1$\uparrow$".
struct Column {
  std::string prefix;
  std::vector<std::pair<std::string, Direction>> metrics;
  std::string align = "c";   // l, c, r, or a p{...} spec
  bool ranked = true;        // bold/underline within each rank group
  // Direction of part p of this column's cells: metrics[p].second (or none).
};

struct Row {
  std::vector<Cell> cells;
  std::string rank_group;  // rows with the same group are ranked together ("" = one group)
};

struct Table {
  std::string label;       // "tab:fair-vlad"
  std::string caption;
  std::string size = "\\small";
  std::vector<Column> columns;
  std::vector<Row> rows;
  std::vector<int> midrule_after;   // extra \midrule after these row indices
  bool rank_across_rows = false;    // rank the ranked columns of each row instead of each column
  std::vector<std::string> notes;   // emitted as % comment lines under the header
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

// Ranking: for every ranked column and every part p with a direction, among rows of one rank
// group, the best displayed value (after rounding to the printed decimals) is bold and the
// second-best underlined; equal displayed values share the mark. Groups with < 2 numeric
// entries are not marked.
std::string render_latex(const Table& table, const TexHeader& header);
// Plain-text rendering for the terminal (same content, no marks, aligned columns).
std::string render_text(const Table& table);

}  // namespace pr
