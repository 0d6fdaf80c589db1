#include "draftlab/report/html.hpp"

#include <algorithm>
#include <fstream>
#include <stdexcept>

#include "draftlab/core/file.hpp"

namespace draftlab::report {

std::string escape_html(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string base64(std::string_view bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 |
                       static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += kAlphabet[v >> 6 & 63];
    out += kAlphabet[v & 63];
  }
  const std::size_t rest = bytes.size() - i;
  if (rest > 0) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (rest == 2) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += rest == 2 ? kAlphabet[v >> 6 & 63] : '=';
    out += '=';
  }
  return out;
}

void write_file(const std::filesystem::path& path, std::string_view bytes) { write_file_replacing(path, bytes); }

Page::Page(std::string title) : title_(std::move(title)) {}

void Page::heading(const std::string& text, int level) {
  level = std::clamp(level, 1, 4);
  // Not "h" + std::to_string(level): GCC 12 warns wrongly (-Wrestrict) about that at -O3.
  const std::string tag{'h', static_cast<char>('0' + level)};
  std::string h = "<";
  h += tag;
  h += ">";
  h += escape_html(text);
  h += "</";
  h += tag;
  h += ">";
  body_.push_back(std::move(h));
}

void Page::paragraph(const std::string& text) { body_.push_back("<p>" + escape_html(text) + "</p>"); }

void Page::preformatted(const std::string& text) { body_.push_back("<pre>" + escape_html(text) + "</pre>"); }

void Page::html(std::string fragment) { body_.push_back(std::move(fragment)); }

void Page::table(const Table& t) {
  std::string h = "<table";
  if (!t.id.empty()) h += " id=\"" + escape_html(t.id) + "\"";
  h += ">";
  if (!t.caption.empty()) h += "<caption>" + escape_html(t.caption) + "</caption>";
  auto align = [&](std::size_t col) {
    return col < t.numeric.size() && t.numeric[col] ? std::string(" class=\"num\"") : std::string();
  };
  h += "<thead><tr>";
  for (std::size_t c = 0; c < t.header.size(); ++c)
    h += "<th" + align(c) + ">" + escape_html(t.header[c]) + "</th>";
  h += "</tr></thead><tbody>";
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const bool flag = std::find(t.flagged.begin(), t.flagged.end(), r) != t.flagged.end();
    h += flag ? "<tr class=\"flag\">" : "<tr>";
    for (std::size_t c = 0; c < t.rows[r].size(); ++c)
      h += "<td" + align(c) + ">" + escape_html(t.rows[r][c]) + "</td>";
    h += "</tr>";
  }
  h += "</tbody></table>";
  if (!t.note.empty()) h += "<p class=\"note\">" + escape_html(t.note) + "</p>";
  body_.push_back(std::move(h));
}

void Page::figure(const Figure& f) {
  const bool good_name = !f.name.empty() && std::all_of(f.name.begin(), f.name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
  if (!good_name) throw std::invalid_argument("figure name '" + f.name + "' must be letters, digits, _ or -");
  for (const auto& r : files_)
    if (r.name == f.name) throw std::invalid_argument("figure name '" + f.name + "' used twice");
  Rendered r{f.name, render_png(f.plot, f.size), render_svg(f.plot, f.size)};
  const std::string name = escape_html(f.name);
  body_.push_back("<figure id=\"" + name + "\"><img src=\"data:image/png;base64," + base64(r.png) +
                  "\" width=\"" + std::to_string(f.size.width_px) + "\" height=\"" +
                  std::to_string(f.size.height_px) + "\" alt=\"" + escape_html(f.caption) +
                  "\"><figcaption>" + escape_html(f.caption) + " <span class=\"files\">(<a href=\"figures/" +
                  name + ".png\">PNG</a>, <a href=\"figures/" + name +
                  ".svg\">SVG</a>)</span></figcaption></figure>");
  files_.push_back(std::move(r));
}

std::string Page::text() const {
  std::string h =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"generator\" content=\"draftlab\">\n<title>" +
      escape_html(title_) +
      "</title>\n<style>\n"
      "body{font-family:'DejaVu Sans',sans-serif;margin:2em auto;max-width:1100px;padding:0 1em;color:#222}\n"
      "h1{font-size:1.6em}h2{font-size:1.3em;margin-top:2em;border-bottom:1px solid #ccc}\n"
      "table{border-collapse:collapse;margin:1em 0;font-size:.9em}caption{text-align:left;font-weight:bold;"
      "padding:.3em 0}\n"
      "th,td{border:1px solid #ccc;padding:.2em .6em}th{background:#f3f3f3}td.num,th.num{text-align:right;"
      "font-variant-numeric:tabular-nums}\n"
      "tr.flag td{background:#fde8e0}p.note{font-size:.85em;color:#555}\n"
      "figure{margin:1.5em 0}figure img{max-width:100%;height:auto;border:1px solid #eee}"
      "figcaption{font-size:.9em;color:#333}\n"
      "pre{background:#f7f7f7;padding:.8em;overflow-x:auto;font-size:.85em}\n"
      "</style>\n</head>\n<body>\n<h1>" +
      escape_html(title_) + "</h1>\n";
  for (const auto& part : body_) h += part + "\n";
  h += "</body>\n</html>\n";
  return h;
}

std::filesystem::path Page::write(const std::filesystem::path& dir) const {
  std::filesystem::create_directories(dir / "figures");
  for (const auto& r : files_) {
    write_file(dir / "figures" / (r.name + ".png"), r.png);
    write_file(dir / "figures" / (r.name + ".svg"), r.svg);
  }
  const auto index = dir / "index.html";
  write_file(index, text());
  return index;
}

}  // namespace draftlab::report
