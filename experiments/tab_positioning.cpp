// tab:positioning: the descriptor families of the paper, with the "eig.?" and "seed?" columns derived
// from this project's descriptor specs wherever a family is implemented (the YAML's claims are checked).
#include <fmt/format.h>

#include "common.h"
#include "experiments.h"

namespace pr::experiments {

namespace {

bool conditioned_on_seeds(const DescriptorSpec& spec) { return spec.family() == DescriptorFamily::dgm; }

std::string yes_no(bool value) { return value ? "yes" : "no"; }

}  // namespace

ExperimentOutput run_tab_positioning(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  const ConfigNode families = config["families"];
  if (!families.is_sequence() || families.size() == 0) families.fail("needs a list of descriptor families");
  config.allow({"caption", "published", "tolerance"});
  config.reject_unknown();

  ExperimentOutput output;
  Table table = paper_table(context);
  table.size = FontSize::footnotesize;
  table.columns = {Column::ragged_paragraph("family", 0.22), Column::ragged_paragraph("primary signal", 0.31),
                   Column::centered("eig.?"), Column::centered("seed?"),
                   Column::ragged_paragraph("role in this paper", 0.21)};
  for (std::size_t i = 0; i < families.size(); ++i) {
    const ConfigNode family = families.at(i);
    const std::string name = family["family"].as_string();
    std::string eig = family["eig"].as_string();
    std::string seed = family["seed"].as_string();
    const std::vector<std::string> methods = family["methods"].as_strings();
    nlohmann::json entry = {
        {"signal", family["signal"].as_string()}, {"role", family["role"].as_string()}, {"methods", methods}};
    if (methods.empty()) {
      entry["derived"] = false;  // not implemented here: the paper's words
    } else {
      // Every implemented member must agree with the family's row, or the row is wrong.
      const DescriptorSpec first = named_descriptor(context, methods.front());
      const bool needs_eigen = first.needs_spectrum();
      const bool seeded = conditioned_on_seeds(first);
      for (const std::string& method : methods) {
        const DescriptorSpec spec = named_descriptor(context, method);
        if (spec.needs_spectrum() != needs_eigen || conditioned_on_seeds(spec) != seeded)
          family["methods"].fail(
              fmt::format("{} and {} differ in eigendecomposition or seeding; split the family",
                          methods.front(), method));
      }
      if (eig != yes_no(needs_eigen))
        family["eig"].fail(fmt::format("says '{}' but {} {} an eigendecomposition", eig, methods.front(),
                                       needs_eigen ? "needs" : "does not need"));
      if (seed != yes_no(seeded))
        family["seed"].fail(fmt::format("says '{}' but {} {} seed-conditioned", seed, methods.front(),
                                        seeded ? "is" : "is not"));
      entry["derived"] = true;
    }
    family.reject_unknown();
    entry["eig"] = eig;
    entry["seed"] = seed;
    output.values["families"][name] = entry;
    Row row;
    for (const std::string& text :
         {name, family["signal"].as_string(), eig, seed, family["role"].as_string()})
      row.cells.push_back(Cell::text(text));
    table.rows.push_back(std::move(row));
  }
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
