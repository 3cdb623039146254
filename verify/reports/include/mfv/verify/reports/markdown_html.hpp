// The HTML of the Markdown the reports write: headings, paragraphs with **bold** and `code`,
// tables, fenced code blocks; image links are left out (the HTML pages inline their SVGs).
#pragma once

#include <string>

namespace mfv::verify {

/// Text for HTML or XML: & < > " escaped, control characters other than newline and tab replaced
/// by spaces.
std::string xml_escape(const std::string& s);

/// HTML text (special characters escaped) of Markdown made of "#"-headings, paragraphs, tables
/// whose rows start with '|' (the first row the header, the second the separator), fenced ```
/// blocks and ![...](...) image lines.
std::string markdown_to_html(const std::string& markdown);

/// A self-contained HTML page: the title (escaped) as <title> and <h1>, then body_html, with the
/// reports' style (tables, figures, inlined SVGs).
std::string html_document(const std::string& title, const std::string& body_html);

}  // namespace mfv::verify
