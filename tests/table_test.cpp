// The table writer's column kinds, cell marks, percent cells and escaping (src/repro/table.h).
// The golden rendering and the ranking rules are tested in repro_test.cpp.
#include <doctest/doctest.h>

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
