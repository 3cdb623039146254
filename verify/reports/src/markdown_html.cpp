#include "mfv/verify/reports/markdown_html.hpp"

#include <sstream>
#include <vector>

namespace mfv::verify {

std::string xml_escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') out += ' ';
        else out += c;
    }
  }
  return out;
}

namespace {

std::string escape(const std::string& s) { return xml_escape(s); }

/// **bold** and `code` inside escaped text.
std::string inline_markup(const std::string& text) {
  std::string s = escape(text), out;
  bool bold = false, code = false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!code && s.compare(i, 2, "**") == 0) {
      out += bold ? "</b>" : "<b>";
      bold = !bold;
      ++i;
    } else if (s[i] == '`') {
      out += code ? "</code>" : "<code>";
      code = !code;
    } else {
      out += s[i];
    }
  }
  if (bold) out += "</b>";
  if (code) out += "</code>";
  return out;
}

/// The cells of a table row "| a | b |" (an escaped '\|' stays in its cell).
std::vector<std::string> cells(const std::string& row) {
  std::vector<std::string> out;
  std::string cell;
  for (std::size_t i = 1; i < row.size(); ++i) {
    if (row[i] == '\\' && i + 1 < row.size() && row[i + 1] == '|') {
      cell += '|';
      ++i;
    } else if (row[i] == '|') {
      const auto b = cell.find_first_not_of(' '), e = cell.find_last_not_of(' ');
      out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
      cell.clear();
    } else {
      cell += row[i];
    }
  }
  return out;
}

}  // namespace

std::string markdown_to_html(const std::string& markdown) {
  std::istringstream in(markdown);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  std::string out, paragraph;
  const auto flush = [&] {
    if (!paragraph.empty()) out += "<p>" + inline_markup(paragraph) + "</p>\n";
    paragraph.clear();
  };
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const std::string& l = lines[k];
    if (l.rfind("```", 0) == 0) {
      flush();
      out += "<pre>";
      for (++k; k < lines.size() && lines[k].rfind("```", 0) != 0; ++k) out += escape(lines[k]) + "\n";
      out += "</pre>\n";
    } else if (l.rfind('#', 0) == 0) {
      flush();
      const auto level = l.find_first_not_of('#');
      out += "<h" + std::to_string(level) + ">" + inline_markup(l.substr(level + 1)) + "</h" + std::to_string(level) + ">\n";
    } else if (l.rfind('|', 0) == 0) {
      flush();
      out += "<table>\n";
      bool header = true;
      for (; k < lines.size() && lines[k].rfind('|', 0) == 0; ++k) {
        if (lines[k].rfind("|---", 0) == 0) continue;
        const char* tag = header ? "th" : "td";
        out += "<tr>";
        for (const auto& c : cells(lines[k])) out += std::string("<") + tag + ">" + inline_markup(c) + "</" + tag + ">";
        out += "</tr>\n";
        header = false;
      }
      --k;
      out += "</table>\n";
    } else if (l.empty() || l.rfind("![", 0) == 0) {
      flush();
    } else {
      paragraph += (paragraph.empty() ? "" : " ") + l;
    }
  }
  flush();
  return out;
}

std::string html_document(const std::string& title, const std::string& body_html) {
  return "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" + xml_escape(title) +
         "</title><style>body{font-family:sans-serif;max-width:1000px;margin:2em auto}pre{white-space:pre-wrap}"
         "svg{max-width:100%;height:auto}table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #aaa;padding:2px 6px;"
         "font-size:90%}figcaption{font-style:italic}</style></head><body><h1>" +
         xml_escape(title) + "</h1>\n" + body_html + "</body></html>\n";
}

}  // namespace mfv::verify
