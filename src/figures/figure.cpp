#include "figures/figure.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>

#include <cairo-pdf.h>
#include <cairo.h>
#include <fmt/format.h>

#include "core/errors.h"
#include "core/fs.h"
#include "core/log.h"

extern char** environ;

namespace pr {
namespace {

namespace fs = std::filesystem;

std::atomic<unsigned> g_temp_counter{0};

fs::path with_suffix(const fs::path& base, const std::string& extension) {
  return fs::path(base.string() + extension);
}

fs::path temp_beside(const fs::path& target) {
  return fs::path(target.string() + ".tmp." + std::to_string(::getpid()) + "." +
                  std::to_string(g_temp_counter.fetch_add(1)));
}

// ---------------------------------------------------------------- cairo panel grid
constexpr double kMargin = 16, kGap = 14, kTitleHeight = 28, kTitleFont = 17, kCaptionFont = 15;
constexpr double kCaptionHeight = 34, kBarWidth = 22, kBarArea = 150, kTickFont = 13;

cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using ContextPtr = std::unique_ptr<cairo_t, ContextDeleter>;

void check_status(cairo_status_t status, const std::string& what) {
  if (status != CAIRO_STATUS_SUCCESS)
    throw ExternalToolError(what + ": cairo: " + cairo_status_to_string(status));
}

SurfacePtr image_surface(const Image& image) {
  SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, image.width, image.height));
  check_status(cairo_surface_status(surface.get()), "image surface");
  cairo_surface_flush(surface.get());
  unsigned char* data = cairo_image_surface_get_data(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  for (int y = 0; y < image.height; ++y) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.pixel(x, y);
      row[x] = (std::uint32_t{p[0]} << 16) | (std::uint32_t{p[1]} << 8) | std::uint32_t{p[2]};
    }
  }
  cairo_surface_mark_dirty(surface.get());
  return surface;
}

// Draws `text` centred on x at baseline y, shrinking the font so it fits in max_width.
void centred_text(cairo_t* cr, const std::string& text, double x, double y, double font_size,
                  double max_width) {
  if (text.empty()) return;
  cairo_set_font_size(cr, font_size);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  if (extents.x_advance > max_width && extents.x_advance > 0) {
    cairo_set_font_size(cr, font_size * max_width / extents.x_advance);
    cairo_text_extents(cr, text.c_str(), &extents);
  }
  cairo_move_to(cr, x - extents.x_advance / 2, y);
  cairo_show_text(cr, text.c_str());
}

struct GridLayout {
  int columns = 1, rows = 1;
  double cell_width = 0, cell_height = 0;  // image area of a cell
  double grid_width = 0, grid_height = 0;  // all cells with titles and gaps
  double page_width = 0, page_height = 0;
};

GridLayout layout_grid(const std::vector<Panel>& panels, int columns, bool caption, bool colorbar) {
  GridLayout layout;
  layout.columns = std::min<int>(columns, static_cast<int>(panels.size()));
  layout.rows = static_cast<int>((panels.size() + static_cast<std::size_t>(layout.columns) - 1) /
                                 static_cast<std::size_t>(layout.columns));
  for (const auto& panel : panels) {
    layout.cell_width = std::max(layout.cell_width, static_cast<double>(panel.image.width));
    layout.cell_height = std::max(layout.cell_height, static_cast<double>(panel.image.height));
  }
  layout.grid_width = layout.columns * layout.cell_width + (layout.columns - 1) * kGap;
  layout.grid_height = layout.rows * (kTitleHeight + layout.cell_height) + (layout.rows - 1) * kGap;
  layout.page_width = std::ceil(2 * kMargin + layout.grid_width + (colorbar ? kBarArea : 0.0));
  layout.page_height = std::ceil(2 * kMargin + layout.grid_height + (caption ? kCaptionHeight : 0.0));
  return layout;
}

std::string tick_label(double value) {
  if (value == 0.0) return "0";
  return fmt::format("{:.3g}", value);
}

void draw_grid(cairo_t* cr, const GridLayout& layout, const std::vector<Panel>& panels,
               const std::vector<SurfacePtr>& images, const std::string& caption,
               const ColorbarSpec* colorbar) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const int row = static_cast<int>(i) / layout.columns, column = static_cast<int>(i) % layout.columns;
    const double x = kMargin + column * (layout.cell_width + kGap);
    const double y = kMargin + row * (kTitleHeight + layout.cell_height + kGap);
    cairo_set_source_rgb(cr, 0, 0, 0);
    centred_text(cr, panels[i].title, x + layout.cell_width / 2, y + kTitleHeight - 9, kTitleFont,
                 layout.cell_width);
    const double image_x = x + std::floor((layout.cell_width - panels[i].image.width) / 2);
    const double image_y = y + kTitleHeight + std::floor((layout.cell_height - panels[i].image.height) / 2);
    cairo_set_source_surface(cr, images[i].get(), image_x, image_y);
    cairo_paint(cr);
  }
  if (!caption.empty()) {
    cairo_set_source_rgb(cr, 0, 0, 0);
    centred_text(cr, caption, kMargin + layout.grid_width / 2,
                 kMargin + layout.grid_height + kCaptionHeight - 10, kCaptionFont,
                 layout.page_width - 2 * kMargin);
  }
  if (colorbar) {
    const double bar_x = kMargin + layout.grid_width + 24;
    const double bar_top = kMargin + kTitleHeight + 0.1 * layout.cell_height;
    const double bar_bottom = kMargin + layout.grid_height - 0.1 * layout.cell_height;
    const double bar_height = bar_bottom - bar_top;
    // A linear gradient stays a smooth vector shading in the PDF (no seams between bands).
    cairo_pattern_t* gradient = cairo_pattern_create_linear(0, bar_bottom, 0, bar_top);
    constexpr int kStops = 64;
    for (int s = 0; s <= kStops; ++s) {
      const double t = static_cast<double>(s) / kStops;
      const Eigen::Vector3d c = colormap_color(colorbar->colormap, t);
      cairo_pattern_add_color_stop_rgb(gradient, t, c(0), c(1), c(2));
    }
    cairo_rectangle(cr, bar_x, bar_top, kBarWidth, bar_height);
    cairo_set_source(cr, gradient);
    cairo_fill(cr);
    cairo_pattern_destroy(gradient);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1.0);
    cairo_rectangle(cr, bar_x, bar_top, kBarWidth, bar_height);
    cairo_stroke(cr);
    cairo_set_font_size(cr, kTickFont);
    double widest = 0;
    constexpr int kTicks = 5;
    for (int t = 0; t < kTicks; ++t) {
      const double fraction = static_cast<double>(t) / (kTicks - 1);
      const double value = colorbar->vmin + fraction * (colorbar->vmax - colorbar->vmin);
      const double y = bar_bottom - fraction * bar_height;
      cairo_move_to(cr, bar_x + kBarWidth, y);
      cairo_line_to(cr, bar_x + kBarWidth + 5, y);
      cairo_stroke(cr);
      const std::string label = tick_label(value);
      cairo_text_extents_t extents;
      cairo_text_extents(cr, label.c_str(), &extents);
      widest = std::max(widest, extents.x_advance);
      cairo_move_to(cr, bar_x + kBarWidth + 8,
                    y - extents.y_bearing - extents.height / 2);  // centred on the tick
      cairo_show_text(cr, label.c_str());
    }
    if (!colorbar->label.empty()) {
      cairo_save(cr);
      const double label_x = bar_x + kBarWidth + 8 + widest + 10 + kTickFont;
      cairo_translate(cr, label_x, bar_top + bar_height / 2);
      cairo_rotate(cr, -M_PI / 2);
      centred_text(cr, colorbar->label, 0, 0, kTickFont, bar_height);
      cairo_restore(cr);
    }
  }
}

// ---------------------------------------------------------------- gnuplot
std::string gnuplot_quote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) {
    if (c == '\'')
      quoted += "''";  // gnuplot single-quoted strings: '' is a literal quote
    else if (c == '\n')
      quoted += ' ';
    else
      quoted += c;
  }
  return quoted + "'";
}

std::string data_word(const std::string& text) {
  std::string word = "\"";
  for (char c : text) word += (c == '"' || c == '\n') ? '\'' : c;
  return word + "\"";
}

std::string number(double value) { return std::isfinite(value) ? fmt::format("{:.17g}", value) : "NaN"; }

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

// Colour-blind-safe line colours (Okabe–Ito), shared by line and bar plots.
const char* kStyle = R"(set termoption noenhanced
set linetype 1 lc rgb '#0072B2' lw 2 pt 7 ps 0.7
set linetype 2 lc rgb '#D55E00' lw 2 pt 5 ps 0.7
set linetype 3 lc rgb '#009E73' lw 2 pt 9 ps 0.8
set linetype 4 lc rgb '#CC79A7' lw 2 pt 11 ps 0.8
set linetype 5 lc rgb '#E69F00' lw 2 pt 13 ps 0.8
set linetype 6 lc rgb '#56B4E9' lw 2 pt 15 ps 0.8
set linetype 7 lc rgb '#F0E442' lw 2 pt 4 ps 0.7
set linetype 8 lc rgb '#000000' lw 2 pt 6 ps 0.7
set linetype cycle 8
set border lw 1
set grid lc rgb '#dddddd' lw 1
)";

std::string terminal_line(bool pdf, int width, int height) {
  if (pdf)
    return fmt::format("set terminal pdfcairo size {:.3f}in,{:.3f}in font 'DejaVu Sans,9' noenhanced\n",
                       width / 128.0, height / 128.0);
  return fmt::format("set terminal pngcairo size {},{} font 'DejaVu Sans,10' noenhanced\n", width, height);
}

// Runs gnuplot on `script` (which writes to pdf_temp and png_temp), then moves both outputs to
// base.pdf / base.png. gnuplot's stderr goes into the error message on failure.
void run_gnuplot(const fs::path& base, const std::string& body, int width, int height) {
  if (base.has_parent_path())
    fs::create_directories(base.parent_path());  // the script is written beside the outputs
  const fs::path pdf = with_suffix(base, ".pdf"), png = with_suffix(base, ".png");
  const fs::path pdf_temp = temp_beside(pdf), png_temp = temp_beside(png);
  const fs::path script_path = temp_beside(with_suffix(base, ".gp")),
                 stderr_path = temp_beside(with_suffix(base, ".err"));
  std::string script = kStyle;
  script +=
      terminal_line(true, width, height) + "set output " + gnuplot_quote(pdf_temp.string()) + "\n" + body;
  script +=
      terminal_line(false, width, height) + "set output " + gnuplot_quote(png_temp.string()) + "\n" + body;
  script += "unset output\n";
  {
    std::ofstream out(script_path);
    out << script;
    if (!out) throw StorageError(script_path.string() + ": cannot write gnuplot script");
  }
  auto cleanup = [&] {
    std::error_code ec;
    for (const auto& p : {script_path, stderr_path, pdf_temp, png_temp}) fs::remove(p, ec);
  };
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const std::string script_arg = script_path.string();
  char* argv[] = {const_cast<char*>("gnuplot"), const_cast<char*>(script_arg.c_str()), nullptr};
  pid_t pid = -1;
  const int spawn_error = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawn_error != 0) {
    cleanup();
    throw ExternalToolError("plots need gnuplot (apt-get install gnuplot-nox): " +
                            std::string(std::strerror(spawn_error)));
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  std::string errors;
  {
    std::ifstream in(stderr_path);
    errors.assign((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  const bool exited_ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  std::error_code ec;
  const bool outputs_ok = fs::file_size(pdf_temp, ec) > 0 && !ec && fs::file_size(png_temp, ec) > 0 && !ec;
  if (!exited_ok || !outputs_ok) {
    cleanup();
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
      throw ExternalToolError("plots need gnuplot (apt-get install gnuplot-nox)");
    for (char& c : errors)
      if (c == '\n') c = ' ';
    throw ExternalToolError(base.string() + ": gnuplot failed (status " + std::to_string(status) +
                            "): " + errors);
  }
  if (!errors.empty()) log_warning(base.string() + ": gnuplot: " + errors.substr(0, errors.find('\n')));
  fs::rename(pdf_temp, pdf);
  fs::rename(png_temp, png);
  cleanup();
}

}  // namespace

std::string encode_png(const Image& image) {
  SurfacePtr surface = image_surface(image);
  std::string bytes;
  check_status(cairo_surface_write_to_png_stream(surface.get(), append_to_string, &bytes), "encode png");
  return bytes;
}

Image decode_png(const std::string& bytes) {
  struct Reader {
    const std::string* bytes;
    std::size_t offset = 0;
  } reader{&bytes};
  auto read = [](void* closure, unsigned char* data, unsigned int length) -> cairo_status_t {
    auto* r = static_cast<Reader*>(closure);
    if (r->offset + length > r->bytes->size()) return CAIRO_STATUS_READ_ERROR;
    std::memcpy(data, r->bytes->data() + r->offset, length);
    r->offset += length;
    return CAIRO_STATUS_SUCCESS;
  };
  SurfacePtr surface(cairo_image_surface_create_from_png_stream(read, &reader));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
    throw InvalidInputError(std::string("png: cannot decode: ") +
                            cairo_status_to_string(cairo_surface_status(surface.get())));
  cairo_surface_flush(surface.get());
  const cairo_format_t format = cairo_image_surface_get_format(surface.get());
  if (format != CAIRO_FORMAT_RGB24 && format != CAIRO_FORMAT_ARGB32)
    throw InvalidInputError("png: unsupported pixel format");
  Image image;
  image.width = cairo_image_surface_get_width(surface.get());
  image.height = cairo_image_surface_get_height(surface.get());
  image.rgb.resize(static_cast<std::size_t>(image.width) * image.height * 3);
  const unsigned char* data = cairo_image_surface_get_data(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  for (int y = 0; y < image.height; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < image.width; ++x) {
      std::uint8_t* p = image.pixel(x, y);
      p[0] = static_cast<std::uint8_t>(row[x] >> 16);
      p[1] = static_cast<std::uint8_t>(row[x] >> 8);
      p[2] = static_cast<std::uint8_t>(row[x]);
    }
  }
  return image;
}

std::pair<int, int> panel_grid_size(const std::vector<Panel>& panels, int columns, bool has_caption,
                                    bool has_colorbar) {
  if (panels.empty() || columns < 1)
    throw InvalidInputError("panel grid: needs panels and at least one column");
  const GridLayout layout = layout_grid(panels, columns, has_caption, has_colorbar);
  return {static_cast<int>(layout.page_width), static_cast<int>(layout.page_height)};
}

namespace {

// Draws one page twice, as PDF (points) and PNG (pixels), and writes both atomically.
void write_pdf_and_png(const fs::path& base, double width, double height,
                       const std::function<void(cairo_t*)>& draw) {
  std::string pdf_bytes;
  {
    SurfacePtr pdf(cairo_pdf_surface_create_for_stream(append_to_string, &pdf_bytes, width, height));
    check_status(cairo_surface_status(pdf.get()), base.string() + ".pdf");
    // A fixed creation date keeps the PDF bytes a function of the figure's content.
    cairo_pdf_surface_set_metadata(pdf.get(), CAIRO_PDF_METADATA_CREATE_DATE, "2000-01-01T00:00:00");
    cairo_pdf_surface_set_metadata(pdf.get(), CAIRO_PDF_METADATA_CREATOR, "paper_repro");
    ContextPtr cr(cairo_create(pdf.get()));
    draw(cr.get());
    check_status(cairo_status(cr.get()), base.string() + ".pdf");
    cr.reset();
    cairo_surface_finish(pdf.get());
    check_status(cairo_surface_status(pdf.get()), base.string() + ".pdf");
  }
  std::string png_bytes;
  {
    SurfacePtr png(
        cairo_image_surface_create(CAIRO_FORMAT_RGB24, static_cast<int>(width), static_cast<int>(height)));
    check_status(cairo_surface_status(png.get()), base.string() + ".png");
    ContextPtr cr(cairo_create(png.get()));
    draw(cr.get());
    check_status(cairo_status(cr.get()), base.string() + ".png");
    cr.reset();
    cairo_surface_flush(png.get());
    check_status(cairo_surface_write_to_png_stream(png.get(), append_to_string, &png_bytes),
                 base.string() + ".png");
  }
  write_file_atomic(with_suffix(base, ".pdf"), pdf_bytes);
  write_file_atomic(with_suffix(base, ".png"), png_bytes);
}

}  // namespace

void write_panel_grid(const fs::path& base, const std::vector<Panel>& panels, int columns,
                      const std::string& caption_line, const ColorbarSpec* colorbar) {
  if (panels.empty()) throw InvalidInputError(base.string() + ": figure has no panels");
  if (columns < 1) throw InvalidInputError(base.string() + ": columns must be at least 1");
  for (const auto& panel : panels)
    if (panel.image.width <= 0 || panel.image.height <= 0 ||
        panel.image.rgb.size() != static_cast<std::size_t>(panel.image.width) * panel.image.height * 3)
      throw InvalidInputError(base.string() + ": panel '" + panel.title + "' has an inconsistent image");
  if (colorbar) colormap_color(colorbar->colormap, 0.0);  // unknown names fail before anything is written

  const GridLayout layout = layout_grid(panels, columns, !caption_line.empty(), colorbar != nullptr);
  std::vector<SurfacePtr> images;
  for (const auto& panel : panels) images.push_back(image_surface(panel.image));

  write_pdf_and_png(base, layout.page_width, layout.page_height,
                    [&](cairo_t* cr) { draw_grid(cr, layout, panels, images, caption_line, colorbar); });
}

void write_flow_diagram(const fs::path& base, const std::vector<FlowStage>& stages,
                        const std::string& caption_line) {
  if (stages.empty()) throw InvalidInputError(base.string() + ": diagram has no stages");
  constexpr double kMargin = 24, kBoxWidth = 168, kGap = 34, kTitleFont = 15, kLineFont = 10.5,
                   kNoteFont = 11;
  constexpr double kLine = 15, kTop = 20;
  std::size_t max_lines = 0, max_notes = 0;
  for (const auto& stage : stages) {
    max_lines = std::max(max_lines, stage.lines.size());
    max_notes = std::max(max_notes, stage.notes.size());
  }
  const double box_height = 34 + kLine * static_cast<double>(max_lines) + 10;
  const double notes_height = max_notes ? 14 + kLine * static_cast<double>(max_notes) : 0;
  const double width = 2 * kMargin + static_cast<double>(stages.size()) * kBoxWidth +
                       static_cast<double>(stages.size() - 1) * kGap;
  const double height = kTop + box_height + notes_height + (caption_line.empty() ? 0 : 30) + kMargin;
  write_pdf_and_png(base, std::ceil(width), std::ceil(height), [&](cairo_t* cr) {
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_line_width(cr, 1.2);
    for (std::size_t i = 0; i < stages.size(); ++i) {
      const double x = kMargin + static_cast<double>(i) * (kBoxWidth + kGap);
      cairo_set_source_rgb(cr, 0.93, 0.95, 0.98);
      cairo_rectangle(cr, x, kTop, kBoxWidth, box_height);
      cairo_fill_preserve(cr);
      cairo_set_source_rgb(cr, 0.15, 0.2, 0.35);
      cairo_stroke(cr);
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
      centred_text(cr, stages[i].title, x + kBoxWidth / 2, kTop + 22, kTitleFont, kBoxWidth - 10);
      cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
      for (std::size_t l = 0; l < stages[i].lines.size(); ++l)
        centred_text(cr, stages[i].lines[l], x + kBoxWidth / 2, kTop + 40 + kLine * static_cast<double>(l),
                     kLineFont, kBoxWidth - 10);
      cairo_set_source_rgb(cr, 0.55, 0.1, 0.1);
      for (std::size_t n = 0; n < stages[i].notes.size(); ++n)
        centred_text(cr, stages[i].notes[n], x + kBoxWidth / 2,
                     kTop + box_height + 18 + kLine * static_cast<double>(n), kNoteFont,
                     kBoxWidth + kGap - 6);
      if (i + 1 < stages.size()) {  // arrow to the next stage
        const double y = kTop + box_height / 2, x0 = x + kBoxWidth + 3, x1 = x + kBoxWidth + kGap - 3;
        cairo_set_source_rgb(cr, 0.15, 0.2, 0.35);
        cairo_move_to(cr, x0, y);
        cairo_line_to(cr, x1 - 7, y);
        cairo_stroke(cr);
        cairo_move_to(cr, x1, y);
        cairo_line_to(cr, x1 - 9, y - 5);
        cairo_line_to(cr, x1 - 9, y + 5);
        cairo_close_path(cr);
        cairo_fill(cr);
      }
    }
    if (!caption_line.empty()) {
      cairo_set_source_rgb(cr, 0, 0, 0);
      centred_text(cr, caption_line, width / 2, height - kMargin, 12, width - 2 * kMargin);
    }
  });
}

namespace {

// gnuplot data blocks and commands of one line plot; data block names carry `prefix` so several
// plots can share one script (multiplot). Appends the plotted numbers to `csv` (with `panel` first
// when not empty).
void line_plot_script(const fs::path& base, const PlotSpec& spec, const std::string& prefix,
                      const std::string& panel, std::string& data, std::string& body, std::string& csv) {
  if (spec.series.empty())
    throw InvalidInputError(base.string() + ": plot '" + spec.title + "' has no series");
  std::string plot;
  int index = 0;
  for (const auto& series : spec.series) {
    if (series.x.size() != series.y.size())
      throw InvalidInputError(base.string() + ": series '" + series.name + "' has " +
                              std::to_string(series.x.size()) + " x and " + std::to_string(series.y.size()) +
                              " y values");
    std::string block;
    for (std::size_t i = 0; i < series.x.size(); ++i) {
      csv += (panel.empty() ? "" : csv_field(panel) + ",") + csv_field(series.name) + "," +
             number(series.x[i]) + "," + number(series.y[i]) + "\n";
      const bool plottable = std::isfinite(series.x[i]) && std::isfinite(series.y[i]) &&
                             (!spec.log_x || series.x[i] > 0) && (!spec.log_y || series.y[i] > 0);
      if (plottable) block += number(series.x[i]) + " " + number(series.y[i]) + "\n";
    }
    if (block.empty()) {
      log_warning(base.string() + ": series '" + series.name + "' has no plottable points");
      continue;
    }
    const std::string name = "$" + prefix + "s" + std::to_string(index);
    data += name + " << EOD\n" + block + "EOD\n";
    plot += std::string(plot.empty() ? "plot " : ", ") + name + " using 1:2 with linespoints lt " +
            std::to_string(index + 1) + " title " + gnuplot_quote(series.name);
    ++index;
  }
  if (plot.empty())
    throw InvalidInputError(base.string() + ": no series of '" + spec.title + "' has plottable points");
  body += "set title " + gnuplot_quote(spec.title) + "\nset xlabel " + gnuplot_quote(spec.x_label) +
          "\nset ylabel " + gnuplot_quote(spec.y_label) + "\nset key below\n";
  body += spec.log_x ? "set logscale x\n" : "unset logscale x\n";
  body += spec.log_y ? "set logscale y\n" : "unset logscale y\n";
  body += "set yrange [" + (std::isnan(spec.y_min) ? std::string("*") : number(spec.y_min)) + ":" +
          (std::isnan(spec.y_max) ? std::string("*") : number(spec.y_max)) + "]\n";
  body += plot + "\n";
}

}  // namespace

void write_line_plot(const fs::path& base, const PlotSpec& spec) {
  if (spec.width < 64 || spec.height < 64) throw InvalidInputError(base.string() + ": plot size too small");
  std::string csv = "series,x,y\n", data, body;
  line_plot_script(base, spec, "", "", data, body, csv);
  run_gnuplot(base, data + body, spec.width, spec.height);
  write_file_atomic(with_suffix(base, ".csv"), csv);
}

void write_line_plot_grid(const fs::path& base, const std::vector<PlotSpec>& panels, int columns, int width,
                          int height) {
  if (panels.empty()) throw InvalidInputError(base.string() + ": plot grid has no panels");
  if (columns < 1) throw InvalidInputError(base.string() + ": columns must be at least 1");
  if (width < 64 || height < 64) throw InvalidInputError(base.string() + ": plot size too small");
  const int rows = (static_cast<int>(panels.size()) + columns - 1) / columns;
  std::string csv = "panel,series,x,y\n", data, body;
  body += "set multiplot layout " + std::to_string(rows) + "," + std::to_string(columns) + "\n";
  for (std::size_t p = 0; p < panels.size(); ++p)
    line_plot_script(base, panels[p], "p" + std::to_string(p), panels[p].title, data, body, csv);
  body += "unset multiplot\n";
  run_gnuplot(base, data + body, width, height);
  write_file_atomic(with_suffix(base, ".csv"), csv);
}

void write_bar_plot(const fs::path& base, const BarPlotSpec& spec) {
  if (spec.panels.empty()) throw InvalidInputError(base.string() + ": bar plot has no panels");
  std::string csv = "panel,category,series,value\n", data;
  double lowest = 0.0, highest = -INFINITY;
  for (std::size_t p = 0; p < spec.panels.size(); ++p) {
    const BarPanel& panel = spec.panels[p];
    if (panel.categories.empty() || panel.series.empty())
      throw InvalidInputError(base.string() + ": bar panel '" + panel.title +
                              "' has no categories or series");
    if (panel.values.size() != panel.series.size())
      throw InvalidInputError(base.string() + ": bar panel '" + panel.title + "' has " +
                              std::to_string(panel.values.size()) + " value rows for " +
                              std::to_string(panel.series.size()) + " series");
    for (std::size_t s = 0; s < panel.series.size(); ++s)
      if (panel.values[s].size() != panel.categories.size())
        throw InvalidInputError(base.string() + ": bar panel '" + panel.title + "' series '" +
                                panel.series[s] + "' has " + std::to_string(panel.values[s].size()) +
                                " values for " + std::to_string(panel.categories.size()) + " categories");
    data += "$p" + std::to_string(p) + " << EOD\n";
    for (std::size_t c = 0; c < panel.categories.size(); ++c) {
      data += data_word(panel.categories[c]);
      for (std::size_t s = 0; s < panel.series.size(); ++s) {
        const double value = panel.values[s][c];
        data += " " + number(value);
        csv += csv_field(panel.title) + "," + csv_field(panel.categories[c]) + "," +
               csv_field(panel.series[s]) + "," + number(value) + "\n";
        if (std::isfinite(value)) {
          lowest = std::min(lowest, value);
          highest = std::max(highest, value);
        }
      }
      data += "\n";
    }
    data += "EOD\n";
  }
  if (!std::isfinite(highest)) throw InvalidInputError(base.string() + ": bar plot has no finite values");
  const double y_min = std::isnan(spec.y_min) ? lowest : spec.y_min;
  const double y_max =
      std::isnan(spec.y_max) ? highest + 0.05 * std::max(highest - y_min, 1e-12) : spec.y_max;
  if (!(y_max > y_min)) throw InvalidInputError(base.string() + ": bar plot y range is empty");

  const int panels = static_cast<int>(spec.panels.size());
  const int width = spec.width > 0 ? spec.width : 420 * panels;
  std::string body =
      "set datafile missing NaN\nset style data histograms\nset style histogram clustered gap 1\n"
      "set style fill solid 0.9 border rgb '#333333'\nset boxwidth 0.95\nset grid noxtics ytics\n"
      "set xtics nomirror scale 0\nset yrange [" +
      number(y_min) + ":" + number(y_max) + "]\n";
  body += "set multiplot layout 1," + std::to_string(panels) + " title " + gnuplot_quote(spec.title) + "\n";
  for (int p = 0; p < panels; ++p) {
    const BarPanel& panel = spec.panels[static_cast<std::size_t>(p)];
    std::size_t longest = 0;
    for (const auto& c : panel.categories) longest = std::max(longest, c.size());
    body +=
        (longest * panel.categories.size() > 40) ? "set xtics rotate by 35 right\n" : "set xtics norotate\n";
    body += "set title " + gnuplot_quote(panel.title) + "\n";
    body += "set ylabel " + gnuplot_quote(p == 0 ? spec.y_label : std::string()) + "\n";
    body += p == 0 ? "set key top left opaque box\n" : "unset key\n";
    const std::string block = "$p" + std::to_string(p);
    for (std::size_t s = 0; s < panel.series.size(); ++s) {
      body += std::string(s == 0 ? "plot " : ", ") + block + " using " + std::to_string(s + 2) +
              (s == 0 ? ":xtic(1)" : "") + " lt " + std::to_string(s + 1) + " title " +
              gnuplot_quote(panel.series[s]);
    }
    body += "\n";
  }
  body += "unset multiplot\n";
  run_gnuplot(base, data + body, width, spec.height);
  write_file_atomic(with_suffix(base, ".csv"), csv);
}

}  // namespace pr
