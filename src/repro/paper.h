#pragma once
// `paper_repro paper`: the paper's own LaTeX with its tables and figures replaced by the generated
// ones. A table environment whose \label names a regenerated table becomes an \input of the
// generated .tex (which carries its own caption and label); a figure keeps its caption and gets
// the generated PDF in its \includegraphics. Everything else is the paper's text, unchanged, so the
// generated tables are compiled inside the paper's own preamble.
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace pr {

struct PaperAssembly {
  std::string tex;                    // the assembled document
  std::vector<std::string> replaced;  // labels now showing generated output, in document order
  std::vector<std::string> kept;      // labels left as published (nothing generated for them)
};

// `generated(label, kind)` gives the path, as the document should reference it, of the generated
// output for a table ("table") or figure ("figure") label, or nullopt when there is none.
// A figure without a generated PDF gets a framed placeholder, as the paper's source names no file.
// Throws InvalidInputError (naming `source_name`) on an unterminated environment.
PaperAssembly assemble_paper(
    const std::string& paper_tex, const std::string& source_name,
    const std::function<std::optional<std::string>(const std::string& label, const std::string& kind)>&
        generated);

}  // namespace pr
