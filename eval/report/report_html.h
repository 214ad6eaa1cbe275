// A self-contained HTML report: headings, paragraphs, tables, and images embedded in the page
// (PNG as base64 data URIs, SVG inline), so the one file can be mailed or archived.
#pragma once

#include <string>
#include <vector>

namespace tofir::eval {

std::string Base64(const std::string& bytes);
std::string HtmlEscape(const std::string& text);

class HtmlReport {
 public:
  explicit HtmlReport(std::string title);
  void Heading(const std::string& text, int level = 2);
  void Paragraph(const std::string& text);  // escaped
  void Table(const std::vector<std::string>& header,
             const std::vector<std::vector<std::string>>& rows);
  void Png(const std::string& png_bytes, const std::string& caption);
  void Svg(const std::string& svg_text, const std::string& caption);
  // Writes the page atomically; core::Error naming the path on failure.
  void Write(const std::string& path) const;

 private:
  std::string title_;
  std::string body_;
};

}  // namespace tofir::eval
