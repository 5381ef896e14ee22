// Builds a Term from a Reader's interning tables; shared by the Reader and the threaded Reader, whose
// tables are filled by the same definition records. Internal to cramq_log.
#pragma once

#include <utility>
#include <vector>

#include "cramq/core/term.h"
#include "cramq/log/reader.h"

namespace cramq::log::detail {

// An empty Term for an id not (yet) defined. Recursion depth is bounded by format::kMaxTermDepth,
// which the reader enforces when it accepts a definition.
inline Term term_tree(const Reader& reader, TermId id) {
  const TermDef* d = reader.term_def(id);
  if (d == nullptr) return Term();
  switch (d->kind) {
    case TermKind::kAtom:
      return Term::atom(reader.symbol(d->symbol));
    case TermKind::kInteger:
      return Term::integer(d->int_value);
    case TermKind::kFloat:
      return Term::real(d->float_value);
    case TermKind::kString:
      return Term::string(d->text);
    case TermKind::kDesignator:
      return Term::designator(static_cast<std::uint64_t>(d->int_value));
    case TermKind::kPose:
      return Term::pose(d->pose);
    case TermKind::kCompound: {
      std::vector<Term> args;
      args.reserve(d->args.size());
      for (TermId a : d->args) args.push_back(term_tree(reader, a));
      return Term::compound(reader.symbol(d->symbol), std::move(args));
    }
  }
  return Term();
}

}  // namespace cramq::log::detail
