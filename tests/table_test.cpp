// The table writer (src/repro/table.h): the golden rendering, the ranking rules, column kinds, cell
// marks, percent cells and escaping.
#include <doctest/doctest.h>

#include <sstream>
#include <string>

#include "core/errors.h"
#include "repro/table.h"

using namespace pr;

namespace {

Row row(std::vector<Cell> cells, std::string group = "") {
  Row r;
  r.cells = std::move(cells);
  r.rank_group = std::move(group);
  return r;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The header line of the tabular: the line after \toprule.
std::string header_line(const std::string& tex) {
  const std::string rule = "\\toprule\n";
  const auto start = tex.find(rule) + rule.size();
  return tex.substr(start, tex.find('\n', start) - start);
}

CellValue value(double v, int decimals = 3) {
  CellValue part;
  part.value = v;
  part.decimals = decimals;
  return part;
}

CellValue with_spread(double v, double s, int decimals) {
  CellValue part = value(v, decimals);
  part.spread = s;
  return part;
}

Cell cell(std::vector<CellValue> parts) {
  Cell c;
  c.parts = std::move(parts);
  return c;
}

Row grouped_row(std::string group, std::vector<Cell> cells) {
  Row r;
  r.rank_group = std::move(group);
  r.cells = std::move(cells);
  return r;
}

// Two ranked groups plus a single-row group, composite cells, spreads, ties, a lower-is-better
// column and a free-text column with LaTeX specials.
Table golden_table() {
  Table table;
  table.label = "tab:golden";
  table.caption = "Golden table for faust_reg (mAP $\\uparrow$).";
  Column method;
  method.prefix = "method";
  method.align = "l";
  method.ranked = false;
  Column retrieval;
  retrieval.prefix = "FAUST-Reg";
  retrieval.metrics = {{"mAP", Direction::higher}, {"top-1", Direction::higher}};
  Column runtime;
  runtime.metrics = {{"time", Direction::lower}};
  Column note;
  note.prefix = "note";
  note.align = "l";
  note.ranked = false;
  table.columns = {method, retrieval, runtime, note};

  CellValue scientific = value(-50800);
  scientific.scientific = true;
  CellValue signed_zero = value(-0.0001);
  signed_zero.show_sign = true;
  CellValue colored = value(0.115);
  colored.show_sign = true;
  colored.color = "green!45!black";
  CellValue missing;
  missing.text = "n/a";

  table.rows = {
      grouped_row("faust", {Cell::text("DGM"), cell({value(0.360), value(0.530)}),
                            cell({with_spread(1.2, 0.05, 2)}), Cell::text("faust_reg & co")}),
      grouped_row("faust", {Cell::text("HKS"), cell({value(0.297), value(0.5301)}),
                            cell({with_spread(2.0, 0.1, 2)}), Cell::text("n/a")}),
      grouped_row("faust", {Cell::text("WKS"), cell({value(0.602), value(0.850)}),
                            cell({with_spread(1.2, 0.3, 2)}), Cell::text("50% #1")}),
      grouped_row("tosca", {Cell::text("DGM"), cell({value(0.3601), value(0.7)}), cell({value(0.5, 2)}),
                            Cell::text("$\\alpha_1$")}),
      grouped_row("tosca", {Cell::text("HKS"), cell({value(0.3604), missing}), cell({value(0.5, 2)}),
                            cell({signed_zero})}),
      grouped_row("tosca", {Cell::text("WKS"), cell({value(0.35), value(0.65)}), cell({value(0.5, 2)}),
                            cell({colored})}),
      grouped_row("kids", {Cell::text("SI-HKS"), cell({value(0.4), value(0.5)}), cell({value(3.0, 2)}),
                           cell({scientific})}),
  };
  table.midrule_after = {2, 5};
  table.notes = {"values are synthetic"};
  return table;
}

}  // namespace

TEST_CASE("column kinds: each kind renders its LaTeX spec, flush_sides trims the outer padding") {
  Table table;
  table.columns = {Column::label("name"),           Column::centered("shapes"),
                   Column::paragraph("task", 0.30), Column::ragged_paragraph("role", 0.21),
                   Column::math_label("k"),         Column::metric("err.", Direction::lower)};
  table.rows = {row({Cell::text("a"), Cell::number(3, 0), Cell::text("t"), Cell::text("r"), Cell::text("8"),
                     Cell::number(0.5)})};
  const std::string tex = render_latex(table, {});
  CHECK(contains(
      tex, "\\begin{tabular}{lcp{0.30\\linewidth}>{\\raggedright\\arraybackslash}p{0.21\\linewidth}cc}\n"));
  CHECK(header_line(tex) == "name & shapes & task & role & $k$ & err. $\\downarrow$ \\\\");
  table.flush_sides = true;
  CHECK(contains(
      render_latex(table, {}),
      "\\begin{tabular}{@{}lcp{0.30\\linewidth}>{\\raggedright\\arraybackslash}p{0.21\\linewidth}cc@{}}\n"));
  // The terminal shows the math symbol plainly.
  const std::string text = render_text(table);
  CHECK(contains(text, " | k | "));
  CHECK(!contains(text, "$k$"));
}

TEST_CASE("column kinds: tab:datasets' columns reproduce its former hand-written spec") {
  Table table;
  table.columns = {Column::paragraph("dataset", 0.12), Column::paragraph("task", 0.30),
                   Column::centered("shapes"), Column::paragraph("ids/classes", 0.12),
                   Column::paragraph("protocol", 0.26)};
  table.flush_sides = true;
  table.rows = {
      row({Cell::text("a"), Cell::text("b"), Cell::number(1, 0), Cell::number(2, 0), Cell::text("c")})};
  CHECK(contains(render_latex(table, {}),
                 "{@{}p{0.12\\linewidth}p{0.30\\linewidth}cp{0.12\\linewidth}p{0.26\\linewidth}@{}}\n"));
}

TEST_CASE("column kinds: a raw column keeps its spec verbatim, named kinds are never ranked unless metrics") {
  Table table;
  table.columns = {Column{"probe", {}, "p{0.20\\linewidth}", false}, Column::centered("n")};
  table.rows = {row({Cell::text("a"), Cell::number(1)}), row({Cell::text("b"), Cell::number(2)})};
  const std::string tex = render_latex(table, {});
  CHECK(contains(tex, "\\begin{tabular}{p{0.20\\linewidth}c}\n"));
  CHECK(!contains(tex, "\\best{"));
  CHECK(Column::metric("mAP", Direction::higher).ranked);
  CHECK(!Column::metric("mAP", Direction::higher, false).ranked);
}

TEST_CASE(
    "column kinds: a paragraph width that is not a fraction of the line with two decimals is an error") {
  for (const double width : {0.0, -0.1, 1.5, 0.125}) {
    Table table;
    table.label = "tab:widths";
    table.columns = {Column::paragraph("text", width)};
    table.rows = {row({Cell::text("a")})};
    CHECK_THROWS_AS(render_latex(table, {}), InvalidInputError);
    try {
      render_latex(table, {});
    } catch (const InvalidInputError& error) {
      CHECK(contains(error.what(), "tab:widths"));
      CHECK(contains(error.what(), "column 0 (text)"));
    }
  }
  Table full;
  full.columns = {Column::paragraph("text", 1.0)};
  full.rows = {row({Cell::text("a")})};
  CHECK(contains(render_latex(full, {}), "{p{1.00\\linewidth}}"));
}

TEST_CASE("escaping: % in headers and text cells is escaped once, the terminal shows it plainly") {
  Table table;
  table.columns = {Column::label("name"), Column::metric("hit@10%", Direction::higher),
                   Column::metric("hit@10\\%", Direction::higher), Column::label("note")};
  table.rows = {row({Cell::text("a_b"), Cell::number(0.5), Cell::number(0.5), Cell::text("50% of $x_1$")})};
  const std::string tex = render_latex(table, {});
  CHECK(header_line(tex) == "name & hit@10\\% $\\uparrow$ & hit@10\\% $\\uparrow$ & note \\\\");
  CHECK(contains(tex, "a\\_b & 0.500 & 0.500 & 50\\% of $x_1$ \\\\\n"));
  const std::string text = render_text(table);
  CHECK(contains(text, "hit@10% ↑"));
  CHECK(contains(text, "50% of $x_1$"));
}

TEST_CASE("percent cells: a fraction prints as a percentage, ranks by what is shown, spreads scale too") {
  Table table;
  table.columns = {Column::label("method"), Column::metric("share", Direction::higher)};
  table.rows = {row({Cell::text("a"), Cell::percent(0.1234)}), row({Cell::text("b"), Cell::percent(0.5, 0)}),
                row({Cell::text("c"), Cell::percent(0.12341)})};
  table.rows[2].cells[1].parts[0].spread = 0.004;
  const std::string tex = render_latex(table, {});
  CHECK(contains(tex, "a & \\second{12.3\\%} \\\\\n"));
  CHECK(contains(tex, "b & \\best{50\\%} \\\\\n"));
  CHECK(contains(tex, "c & \\second{12.3 $\\pm$ 0.4\\%} \\\\\n"));
  CHECK(contains(render_text(table), "12.3 ± 0.4%"));
  CHECK(format_percent(0.1234) == "12.3%");
  CHECK(format_percent(-0.00001, 2) == "0.00%");  // never -0.00%
}

TEST_CASE("marks: a hand-set mark wraps its part, replaces the ranking there, and Mark::none removes one") {
  Table table;
  table.label = "tab:marks";
  table.columns = {Column::label("probe"), Column::metric("mAP", Direction::higher), Column::label("note")};
  table.rows = {row({Cell::text("x"), Cell::number(0.9), Cell::text("quoted")}),
                row({Cell::text("y"), Cell::number(0.4), Cell::text("plain")})};
  table.mark(0, 2, Mark::second);
  table.mark(1, 1, Mark::best);
  table.mark(0, 1, Mark::none);
  const std::string tex = render_latex(table, {});
  CHECK(contains(tex, "x & 0.900 & \\second{quoted} \\\\\n"));
  CHECK(contains(tex, "y & \\best{0.400} & plain \\\\\n"));
  CHECK(!contains(render_text(table), "\\best"));

  // One part of a composite text cell: "0.361 clean; \best{0.377} best" (tab:followup-design-probes).
  Cell pair;
  pair.separator = "";
  pair.parts.resize(4);
  pair.parts[0].value = 0.361;
  pair.parts[1].text = " clean; ";
  pair.parts[2].value = 0.377;
  pair.parts[3].text = " best";
  table.rows.push_back(row({Cell::text("z"), Cell::text("n/a"), pair}));
  table.mark(2, 2, Mark::best, 2);
  CHECK(contains(render_latex(table, {}), "z & n/a & 0.361 clean; \\best{0.377} best \\\\\n"));
}

TEST_CASE("marks: a mark on a missing row, cell or part is an error naming the table and the cell") {
  Table table;
  table.label = "tab:marks";
  table.columns = {Column::label("probe"), Column::metric("mAP", Direction::higher)};
  table.rows = {row({Cell::text("x"), Cell::number(0.9)})};
  CHECK_THROWS_WITH_AS(table.mark(1, 0, Mark::best),
                       "table tab:marks: cannot mark row 1 column 0 part 0: the table has 1 rows",
                       InvalidInputError);
  CHECK_THROWS_WITH_AS(table.mark(0, 2, Mark::best),
                       "table tab:marks: cannot mark row 0 column 2 part 0: the row has 2 cells",
                       InvalidInputError);
  CHECK_THROWS_WITH_AS(table.mark(0, 1, Mark::best, 1),
                       "table tab:marks: cannot mark row 0 column 1 part 1: the cell has 1 parts",
                       InvalidInputError);
  CHECK(!contains(render_latex(table, {}), "\\best{"));  // a refused mark leaves the table as it was
}

TEST_CASE("font size: small by default, footnotesize on request, nothing for normal") {
  Table table;
  table.columns = {Column::label("a")};
  table.rows = {row({Cell::text("x")})};
  CHECK(contains(render_latex(table, {}), "\\centering\n\\small\n\\begin{tabular}"));
  table.size = FontSize::footnotesize;
  CHECK(contains(render_latex(table, {}), "\\centering\n\\footnotesize\n\\begin{tabular}"));
  table.size = FontSize::normal;
  CHECK(contains(render_latex(table, {}), "\\centering\n\\begin{tabular}"));
}

TEST_CASE("render_text: label and paragraph columns are left-aligned, centred ones right-aligned") {
  Table table;
  table.columns = {Column::ragged_paragraph("family", 0.22), Column::centered("count")};
  table.rows = {row({Cell::text("a"), Cell::number(1, 0)}),
                row({Cell::text("longer"), Cell::number(100, 0)})};
  const std::string text = render_text(table);
  CHECK(contains(text, "a      |     1\n"));
  CHECK(contains(text, "longer |   100\n"));
}

TEST_CASE("labelled cells: a number's mark and colour wrap the number, its label follows outside") {
  Table table;
  table.columns = {Column::label("probe"), Column::paragraph("FAUST mAP", 0.20)};
  Cell pair = Cell::labelled({{0.361, "clean"}, {0.3771, "best"}}, "; ");
  pair.parts[1].mark = Mark::best;
  Cell colored = Cell::labelled({{-0.2, "change"}}, "");
  colored.parts[0].color = "red";
  table.rows = {row({Cell::text("noise"), pair}), row({Cell::text("concat"), colored})};
  const std::string tex = render_latex(table, {});
  CHECK(contains(tex, "noise & 0.361 clean; \\best{0.377} best \\\\\n"));
  CHECK(contains(tex, "concat & \\textcolor{red}{-0.200} change \\\\\n"));
  CHECK(contains(render_text(table), "0.361 clean; 0.377 best"));
}

TEST_CASE("inline quantities: prose numbers and percents are inline math, a % is escaped inside math too") {
  CHECK(inline_math("k=4") == "$k=4$");
  CHECK(inline_number(0.36) == "$0.360$");
  CHECK(inline_number(-0.0001) == "$0.000$");  // never $-0.000$
  CHECK(inline_number(0.1154, 3, true) == "$+0.115$");
  CHECK(inline_percent(0.4781) == "$47.8%$");
  Table table;
  table.columns = {Column::paragraph("Result", 0.27)};
  table.rows = {row({Cell::text("negative for " + inline_percent(0.4781) + " of samples, " +
                                format_percent(0.5, 0) + " kept, " + inline_math("x_1 \\& y #2"))})};
  const std::string tex = render_latex(table, {});
  // A bare % inside $...$ would comment out the rest of the row; _ stays a subscript there.
  CHECK(contains(tex, "negative for $47.8\\%$ of samples, 50\\% kept, $x_1 \\& y \\#2$ \\\\\n"));
  CHECK(contains(render_text(table), "negative for $47.8%$ of samples, 50% kept"));
}

TEST_CASE("render_latex: golden output with groups, ties, spreads, composite and text cells") {
  TexHeader header;
  header.program_version = "0.1.0";
  header.commit = "abc123";
  header.dirty = true;
  header.config_path = "experiments/tab_golden.yaml";
  header.config_hash = "ff00";
  header.lines = {"dataset: synthetic stand-in"};
  const std::string expected =
      "% Generated by paper_repro 0.1.0 (commit abc123, dirty) from experiments/tab_golden.yaml "
      "[config sha256 ff00]\n"
      "% dataset: synthetic stand-in\n"
      "% values are synthetic\n"
      "\\providecommand{\\best}[1]{\\textbf{#1}}\n"
      "\\providecommand{\\second}[1]{\\underline{#1}}\n"
      "\\begin{table}[!htbp]\n"
      "\\centering\n"
      "\\small\n"
      "\\caption{Golden table for faust\\_reg (mAP $\\uparrow$).}\n"
      "\\label{tab:golden}\n"
      "\\begin{tabular}{lccl}\n"
      "\\toprule\n"
      "method & FAUST-Reg mAP$\\uparrow$/top-1$\\uparrow$ & time $\\downarrow$ & note \\\\\n"
      "\\midrule\n"
      "DGM & \\second{0.360} / \\second{0.530} & \\best{1.20 $\\pm$ 0.05} & faust\\_reg \\& co \\\\\n"
      "HKS & 0.297 / \\second{0.530} & \\second{2.00 $\\pm$ 0.10} & n/a \\\\\n"
      "WKS & \\best{0.602} / \\best{0.850} & \\best{1.20 $\\pm$ 0.30} & 50\\% \\#1 \\\\\n"
      "\\midrule\n"
      "DGM & \\best{0.360} / \\best{0.700} & \\best{0.50} & $\\alpha_1$ \\\\\n"
      "HKS & \\best{0.360} / n/a & \\best{0.50} & +0.000 \\\\\n"
      "WKS & \\second{0.350} / \\second{0.650} & \\best{0.50} & \\textcolor{green!45!black}{+0.115} \\\\\n"
      "\\midrule\n"
      "SI-HKS & 0.400 / 0.500 & 3.00 & -5.08e+04 \\\\\n"
      "\\bottomrule\n"
      "\\end{tabular}\n"
      "\\end{table}\n";
  CHECK(render_latex(golden_table(), header) == expected);
}

TEST_CASE("render_latex: ranking uses displayed values and the next distinct value for second") {
  Table table;
  Column column;
  column.metrics = {{"err.", Direction::lower}};
  table.columns = {column};
  // 0.3601 and 0.3604 both print as 0.360: a reader sees a tie, so both are best.
  for (double v : {0.3604, 0.3601, 0.5, 0.5, 0.9}) table.rows.push_back(grouped_row("", {Cell::number(v)}));
  const std::string tex = render_latex(table, {});
  CHECK(tex.find("\\best{0.360} \\\\\n\\best{0.360} \\\\\n\\second{0.500} \\\\\n\\second{0.500} \\\\\n0.900 "
                 "\\\\\n") != std::string::npos);
  // At 4 decimals they differ and only the smaller one is best.
  for (auto& r : table.rows) r.cells[0].parts[0].decimals = 4;
  const std::string finer = render_latex(table, {});
  CHECK(finer.find("\\second{0.3604} \\\\\n\\best{0.3601} \\\\\n0.5000 \\\\\n") != std::string::npos);
}

TEST_CASE("render_latex: a run of equal text cells is one multicolumn, other cells stay apart") {
  Table table;
  table.columns.resize(4);
  table.columns[0].align = "l";
  const std::string reason = "not available: needs DINOv2 features";
  table.rows.push_back(grouped_row(
      "", {Cell::text("DINOv2 lift"), Cell::text(reason), Cell::text(reason), Cell::text(reason)}));
  table.rows.push_back(
      grouped_row("", {Cell::text("n/a"), Cell::text("n/a"), Cell::number(0.5), Cell::text("n/a")}));
  table.rows.push_back(
      grouped_row("", {Cell::text("WKS"), Cell::number(0.25), Cell::text("x"), Cell::text("x")}));
  const std::string tex = render_latex(table, {});
  CHECK(tex.find("DINOv2 lift & \\multicolumn{3}{c}{" + reason + "} \\\\\n") != std::string::npos);
  CHECK(tex.find("n/a & n/a & 0.500 & n/a \\\\\n") != std::string::npos);  // the label column never merges
  CHECK(tex.find("WKS & 0.250 & \\multicolumn{2}{c}{x} \\\\\n") != std::string::npos);
  CHECK(render_text(table).find(reason + " | " + reason) !=
        std::string::npos);  // the terminal shows every cell
}

TEST_CASE("render_latex: rank_across_rows marks the best column of each row (tab:efficiency style)") {
  Table table;
  Column name;
  name.ranked = false;
  Column time;
  time.metrics = {{"sec./shape", Direction::lower}};
  table.columns = {name, time, time, time};
  table.rows = {
      grouped_row("", {Cell::text("a"), Cell::number(0.655), Cell::number(2.059), Cell::number(1.925)}),
      grouped_row("", {Cell::text("b"), Cell::number(7.6), Cell::number(7.4), Cell::number(3.4)})};
  table.rank_across_rows = true;
  const std::string tex = render_latex(table, {});
  CHECK(tex.find("a & \\best{0.655} & 2.059 & \\second{1.925} \\\\") != std::string::npos);
  CHECK(tex.find("b & 7.600 & \\second{7.400} & \\best{3.400} \\\\") != std::string::npos);
}

TEST_CASE("render_latex: unranked columns and single-entry groups carry no marks, bad shapes throw") {
  Table table;
  Column column;
  column.metrics = {{"mAP", Direction::higher}};
  column.ranked = false;
  table.columns = {column};
  table.rows = {grouped_row("", {Cell::number(0.1)}), grouped_row("", {Cell::number(0.2)})};
  CHECK(render_latex(table, {}).find("\\best{0") == std::string::npos);
  table.columns[0].ranked = true;
  CHECK(render_latex(table, {}).find("\\best{0.200}") != std::string::npos);
  table.rows[1].cells.push_back(Cell::text("extra"));
  CHECK_THROWS_AS(render_latex(table, {}), InvalidInputError);
}

TEST_CASE("render_text: aligned plain rendering without LaTeX marks") {
  const std::string text = render_text(golden_table());
  CHECK(text.find("FAUST-Reg mAP↑/top-1↑") != std::string::npos);
  CHECK(text.find("1.20 ± 0.05") != std::string::npos);
  CHECK(text.find("\\best") == std::string::npos);
  CHECK(text.find("faust_reg & co") != std::string::npos);
  // Every table line has its column separators at the same display offsets.
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);  // label: caption
  std::getline(lines, line);
  const auto first_bar = line.find(" | ");
  int checked = 0;
  while (std::getline(lines, line)) {
    if (line.find(" | ") == std::string::npos) continue;
    std::size_t width = 0;
    for (std::size_t i = 0; i < line.find(" | "); ++i)
      width += (static_cast<unsigned char>(line[i]) & 0xC0) != 0x80;
    CHECK(width == first_bar);
    ++checked;
  }
  CHECK(checked == 7);
}
