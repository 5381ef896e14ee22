#include "term_renderer.h"

#include <bit>

#include "cramq/core/term.h"
#include "cramq/prolog/syntax.h"
#include "cramq/store/rows.h"

namespace cramq::prolog {

namespace {
// Terms nest a handful of levels; a deeper chain means an argument cycle, which the schema forbids.
constexpr int kMaxDepth = 10'000;
}  // namespace

namespace {

// A float term's exact value: its hash-cons key holds the double's bits (term_key.h), while `fval`
// has lost NaN (SQLite stores NULL) and the sign of -0.0 (stored as the integer 0).
double float_of(const store::Row& row, int fval_col, int key_col) {
  const std::string key = row.blob(key_col);
  if (key.size() == 9 && static_cast<unsigned char>(key[0]) == static_cast<unsigned char>(TermKind::kFloat)) {
    std::uint64_t bits = 0;
    for (int i = 0; i < 8; ++i) bits |= std::uint64_t{static_cast<unsigned char>(key[1 + i])} << (8 * i);
    return std::bit_cast<double>(bits);
  }
  return row.real(fval_col);
}

}  // namespace

Result<TermRenderer> TermRenderer::load(store::Database& db) {
  TermRenderer renderer;
  CRAMQ_RETURN_IF_ERROR(store::for_each_row(db, "SELECT term, kind, functor, ival, fval, key FROM terms", {},
                                            [&](const store::Row& r) {
                                              Row row;
                                              row.kind = static_cast<int>(r.integer(1));
                                              // With its length: a NUL byte does not end the name.
                                              row.functor = r.text(2);
                                              row.ival = r.integer(3);
                                              row.fval = row.kind == static_cast<int>(TermKind::kFloat)
                                                             ? float_of(r, 4, 5)
                                                             : r.real(4);
                                              renderer.rows_.emplace(r.integer(0), std::move(row));
                                              return Status::ok();
                                            })
                            .with_context("reading terms"));
  CRAMQ_RETURN_IF_ERROR(store::for_each_row(db, "SELECT term, arg FROM term_args ORDER BY term, pos", {},
                                            [&](const store::Row& r) {
                                              auto it = renderer.rows_.find(r.integer(0));
                                              if (it == renderer.rows_.end()) {
                                                return Status::corruption("term_args names term " +
                                                                          std::to_string(r.integer(0)) +
                                                                          ", which is not in terms");
                                              }
                                              it->second.args.push_back(r.integer(1));
                                              return Status::ok();
                                            })
                            .with_context("reading term_args"));
  CRAMQ_RETURN_IF_ERROR(store::for_each_row(db, "SELECT term, x, y, z, qw, qx, qy, qz FROM term_poses", {},
                                            [&](const store::Row& r) {
                                              auto it = renderer.rows_.find(r.integer(0));
                                              // A pose row without its term is harmless for export.
                                              if (it == renderer.rows_.end()) return Status::ok();
                                              for (int i = 0; i < 7; ++i) it->second.pose[i] = r.real(i + 1);
                                              it->second.has_pose = true;
                                              return Status::ok();
                                            })
                            .with_context("reading term_poses"));
  return renderer;
}

Result<std::string> TermRenderer::render(std::int64_t id) {
  if (auto it = cache_.find(id); it != cache_.end()) return it->second;
  std::string text;
  CRAMQ_RETURN_IF_ERROR(render_into(id, text, 0));
  cache_.emplace(id, text);
  return text;
}

Status TermRenderer::render_into(std::int64_t id, std::string& out, int depth) {
  if (depth > kMaxDepth)
    return Status::corruption("term " + std::to_string(id) + " is nested too deeply (a cycle?)");
  if (auto it = cache_.find(id); it != cache_.end()) {
    out += it->second;
    return Status::ok();
  }
  auto it = rows_.find(id);
  if (it == rows_.end())
    return Status::corruption("term " + std::to_string(id) + " is referenced but not in terms");
  const Row& row = it->second;
  switch (static_cast<TermKind>(row.kind)) {
    case TermKind::kAtom:
      out += quote_atom(row.functor);
      return Status::ok();
    case TermKind::kInteger:
      out += std::to_string(row.ival);
      return Status::ok();
    case TermKind::kFloat:
      out += format_float(row.fval);
      return Status::ok();
    case TermKind::kString:
      out += quote_string(row.functor);
      return Status::ok();
    case TermKind::kDesignator:
      // The database-wide designator id is the term id itself (schema.sql: designators.designator).
      out += "desig(" + std::to_string(id) + ")";
      return Status::ok();
    case TermKind::kPose: {
      if (!row.has_pose)
        return Status::corruption("pose term " + std::to_string(id) + " has no term_poses row");
      out += "'Pose'(";
      for (int i = 0; i < 7; ++i) {
        if (i) out += ", ";
        out += format_float(row.pose[i]);
      }
      out += ')';
      return Status::ok();
    }
    case TermKind::kCompound: {
      out += quote_atom(row.functor);
      out += '(';
      for (std::size_t i = 0; i < row.args.size(); ++i) {
        if (i) out += ", ";
        CRAMQ_RETURN_IF_ERROR(render_into(row.args[i], out, depth + 1));
      }
      out += ')';
      return Status::ok();
    }
  }
  return Status::corruption("term " + std::to_string(id) + " has unknown kind " + std::to_string(row.kind));
}

}  // namespace cramq::prolog
