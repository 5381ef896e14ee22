#include "diagnostics.h"

#include <algorithm>
#include <cctype>

#include "cramq/core/caret_excerpt.h"

namespace cramq::datalog {

int SourceSet::add(std::string name, std::string text) {
  sources_.push_back(Source{std::move(name), std::move(text)});
  return static_cast<int>(sources_.size()) - 1;
}

namespace {

struct LineCol {
  int line = 1;
  int col = 1;
  std::size_t line_begin = 0;
  std::size_t line_end = 0;
};

LineCol line_col(const std::string& text, std::size_t offset) {
  LineCol lc;
  offset = std::min(offset, text.size());
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++lc.line;
      lc.line_begin = i + 1;
    }
  }
  lc.col = static_cast<int>(offset - lc.line_begin) + 1;
  lc.line_end = text.find('\n', lc.line_begin);
  if (lc.line_end == std::string::npos) lc.line_end = text.size();
  return lc;
}

const char* severity_name(Diagnostic::Severity s) {
  switch (s) {
    case Diagnostic::Severity::kError:
      return "error";
    case Diagnostic::Severity::kWarning:
      return "warning";
    case Diagnostic::Severity::kNote:
      return "note";
  }
  return "error";
}

}  // namespace

std::string DiagnosticSink::location(Span span) const {
  // A definition without a source: a --facts relation or a synthesized rule.
  if (span.source < 0 || span.source >= sources_->size()) return "the command line";
  const Source& src = sources_->get(span.source);
  LineCol lc = line_col(src.text, span.begin);
  return src.name + ":" + std::to_string(lc.line) + ":" + std::to_string(lc.col);
}

void DiagnosticSink::error(const std::string& code, Span span, std::string message,
                           std::vector<std::string> notes) {
  add(Diagnostic::Severity::kError, code, span, std::move(message), std::move(notes));
}

void DiagnosticSink::warning(const std::string& code, Span span, std::string message,
                             std::vector<std::string> notes) {
  add(Diagnostic::Severity::kWarning, code, span, std::move(message), std::move(notes));
}

void DiagnosticSink::add(Diagnostic::Severity severity, const std::string& code, Span span,
                         std::string message, std::vector<std::string> notes) {
  Diagnostic d;
  d.severity = severity;
  d.code = code;
  d.message = std::move(message);
  d.notes = std::move(notes);
  std::string source_line;
  if (span.source >= 0 && span.source < sources_->size()) {
    const Source& src = sources_->get(span.source);
    LineCol lc = line_col(src.text, span.begin);
    d.file = src.name;
    d.line = lc.line;
    d.col = lc.col;
    std::size_t end = std::min<std::size_t>(std::max(span.end, span.begin + 1), lc.line_end);
    d.length = std::max<int>(1, static_cast<int>(end) - static_cast<int>(span.begin));
    source_line = src.text.substr(lc.line_begin, lc.line_end - lc.line_begin);
  }
  std::string r = d.file.empty() ? std::string()
                                 : d.file + ":" + std::to_string(d.line) + ":" + std::to_string(d.col) + ": ";
  r += severity_name(severity);
  r += "[" + d.code + "]: " + d.message + "\n";
  if (!d.file.empty()) {
    r += caret_excerpt(source_line, static_cast<std::size_t>(d.col), static_cast<std::size_t>(d.length));
  }
  for (const std::string& note : d.notes) r += "  = " + note + "\n";
  d.rendered = std::move(r);
  if (severity == Diagnostic::Severity::kError) ++errors_;
  diagnostics_.push_back(std::move(d));
}

namespace {
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t sub = prev[j - 1] + (std::tolower(a[i - 1]) == std::tolower(b[j - 1]) ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}
}  // namespace

std::string closest_name(std::string_view name, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, name.size() / 3) + 1;
  for (const std::string& c : candidates) {
    std::size_t d = edit_distance(name, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

}  // namespace cramq::datalog
