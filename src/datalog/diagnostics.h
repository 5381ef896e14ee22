// Collects compiler diagnostics and renders them with the source line and a caret (style.md).
#pragma once

#include <deque>
#include <string>
#include <string_view>
#include <vector>

#include "ast.h"
#include "cramq/datalog/engine.h"

namespace cramq::datalog {

// Every source text a compilation reads. A deque so that adding a source never moves the others.
class SourceSet {
 public:
  int add(std::string name, std::string text);
  const Source& get(int index) const { return sources_[static_cast<std::size_t>(index)]; }
  int size() const { return static_cast<int>(sources_.size()); }

 private:
  std::deque<Source> sources_;
};

class DiagnosticSink {
 public:
  explicit DiagnosticSink(const SourceSet& sources) : sources_(&sources) {}

  void error(const std::string& code, Span span, std::string message, std::vector<std::string> notes = {});
  void warning(const std::string& code, Span span, std::string message, std::vector<std::string> notes = {});
  bool has_errors() const { return errors_ > 0; }
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }
  std::vector<Diagnostic> take() { return std::move(diagnostics_); }
  // "file:line:col" of a span, for notes that point elsewhere.
  std::string location(Span span) const;

 private:
  void add(Diagnostic::Severity severity, const std::string& code, Span span, std::string message,
           std::vector<std::string> notes);
  const SourceSet* sources_;
  std::vector<Diagnostic> diagnostics_;
  int errors_ = 0;
};

// The closest name within edit distance 2 (or a third of the name's length), or empty.
std::string closest_name(std::string_view name, const std::vector<std::string>& candidates);

}  // namespace cramq::datalog
