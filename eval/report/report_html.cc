#include "eval/report/report_html.h"

#include "core/markup.h"
#include "io/atomic_file.h"

namespace tofir::eval {

std::string Base64(const std::string& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const uint32_t v = (static_cast<uint8_t>(bytes[i]) << 16) |
                       (static_cast<uint8_t>(bytes[i + 1]) << 8) |
                       static_cast<uint8_t>(bytes[i + 2]);
    out += kAlphabet[v >> 18];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i < bytes.size()) {
    uint32_t v = static_cast<uint8_t>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<uint8_t>(bytes[i + 1]) << 8;
    out += kAlphabet[v >> 18];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string HtmlEscape(const std::string& text) { return core::XmlEscape(text); }

HtmlReport::HtmlReport(std::string title) : title_(std::move(title)) {}

void HtmlReport::Heading(const std::string& text, int level) {
  const std::string tag = "h" + std::to_string(level);
  body_ += "<" + tag + ">" + HtmlEscape(text) + "</" + tag + ">\n";
}

void HtmlReport::Paragraph(const std::string& text) {
  body_ += "<p>" + HtmlEscape(text) + "</p>\n";
}

void HtmlReport::Table(const std::vector<std::string>& header,
                       const std::vector<std::vector<std::string>>& rows) {
  body_ += "<table><tr>";
  for (const std::string& h : header) body_ += "<th>" + HtmlEscape(h) + "</th>";
  body_ += "</tr>\n";
  for (const auto& row : rows) {
    body_ += "<tr>";
    for (const std::string& cell : row) body_ += "<td>" + HtmlEscape(cell) + "</td>";
    body_ += "</tr>\n";
  }
  body_ += "</table>\n";
}

void HtmlReport::Png(const std::string& png_bytes, const std::string& caption) {
  body_ += "<figure><img src=\"data:image/png;base64," + Base64(png_bytes) + "\"><figcaption>" +
           HtmlEscape(caption) + "</figcaption></figure>\n";
}

void HtmlReport::Svg(const std::string& svg_text, const std::string& caption) {
  // Inline SVG: drop any XML prolog before the <svg element.
  const std::size_t start = svg_text.find("<svg");
  body_ += "<figure>" + (start == std::string::npos ? std::string() : svg_text.substr(start)) +
           "<figcaption>" + HtmlEscape(caption) + "</figcaption></figure>\n";
}

void HtmlReport::Write(const std::string& path) const {
  const std::string page =
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" + HtmlEscape(title_) +
      "</title>\n<style>body{font-family:sans-serif;max-width:1100px;margin:auto}"
      "table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #999;padding:3px 8px;"
      "text-align:right}th{background:#eee}figure{display:inline-block;margin:6px}"
      "img{image-rendering:pixelated}</style>\n</head><body>\n<h1>" +
      HtmlEscape(title_) + "</h1>\n" + body_ + "</body></html>\n";
  io::WriteFileAtomic(path, page);
}

}  // namespace tofir::eval
