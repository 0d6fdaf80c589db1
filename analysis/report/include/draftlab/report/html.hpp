#pragma once
// A self-contained HTML page: headings, text, tables and figures. Each figure is embedded
// in the page as a PNG data: URI (the page needs no network and no files beside it to be
// read) and is also written beside it as NAME.png and NAME.svg, for papers.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "draftlab/report/plot.hpp"

namespace draftlab::report {

struct Table {
  std::string id;       // anchor and CSS hook; optional
  std::string caption;  // shown above the table
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<bool> numeric;         // per column: right-aligned; empty = none
  std::vector<std::size_t> flagged;  // rows to highlight (e.g. a large difference)
  std::string note;                  // shown under the table
};

struct Figure {
  std::string name;     // file stem: [A-Za-z0-9_-]+, unique in the page
  std::string caption;  // "Figure 5.3: ..."
  Plot plot;
  Size size{};
};

class Page {
 public:
  explicit Page(std::string title);

  void heading(const std::string& text, int level = 2);
  void paragraph(const std::string& text);
  void preformatted(const std::string& text);
  void table(const Table& table);
  // Renders the figure now (PNG and SVG); throws std::invalid_argument for a bad name or plot.
  void figure(const Figure& figure);
  // Raw HTML the caller has escaped itself (a list of links, a note with markup).
  void html(std::string fragment);

  std::size_t figure_count() const { return files_.size(); }
  // Writes DIR/index.html and DIR/figures/NAME.{png,svg}; creates DIR. Returns index.html's path.
  std::filesystem::path write(const std::filesystem::path& dir) const;
  // The page's HTML as written to index.html.
  std::string text() const;

 private:
  struct Rendered {
    std::string name, png, svg;
  };
  std::string title_;
  std::vector<std::string> body_;
  std::vector<Rendered> files_;
};

std::string escape_html(std::string_view text);
std::string base64(std::string_view bytes);
// Writes bytes to a file, throwing std::runtime_error naming it when that fails.
void write_file(const std::filesystem::path& path, std::string_view bytes);

}  // namespace draftlab::report
