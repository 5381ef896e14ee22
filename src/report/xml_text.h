// Escaping for text and attribute values in the SVG/HTML/JUnit writers.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace cramq::report {

// Escapes & < > " ' and replaces control characters other than \t \n \r (not allowed in XML 1.0).
inline std::string xml_escape(std::string_view text) {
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
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') {
          out += '?';
        } else {
          out += c;
        }
    }
  }
  return out;
}

// A coordinate or length in SVG, to a tenth of a pixel (finer is invisible and only makes pages larger).
inline std::string svg_number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", v);
  return buffer;
}

}  // namespace cramq::report
