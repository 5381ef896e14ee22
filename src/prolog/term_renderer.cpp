#include "term_renderer.h"

#include <bit>

#include "cramq/core/term.h"
#include "cramq/prolog/syntax.h"
#include "cramq/store/statement.h"

namespace cramq::prolog {

using store::Statement;

namespace {
// Terms nest a handful of levels; a deeper chain means an argument cycle, which the schema forbids.
constexpr int kMaxDepth = 10'000;
}  // namespace

namespace {

// A float term's exact value: its hash-cons key holds the double's bits (term_key.h), while `fval`
// has lost NaN (SQLite stores NULL) and the sign of -0.0 (stored as the integer 0).
double float_of(const Statement& stmt, int fval_col, int key_col) {
  const std::string key = stmt.column_text(key_col);
  if (key.size() == 9 && static_cast<unsigned char>(key[0]) == static_cast<unsigned char>(TermKind::kFloat)) {
    std::uint64_t bits = 0;
    for (int i = 0; i < 8; ++i) bits |= std::uint64_t{static_cast<unsigned char>(key[1 + i])} << (8 * i);
    return std::bit_cast<double>(bits);
  }
  return stmt.column_double(fval_col);
}

}  // namespace

Result<TermRenderer> TermRenderer::load(store::Database& db) {
  TermRenderer renderer;
  {
    auto prepared = db.prepare("SELECT term, kind, functor, ival, fval, key FROM terms");
    if (!prepared) return prepared.status();
    Statement& stmt = *prepared;
    while (stmt.next()) {
      Row row;
      row.kind = static_cast<int>(stmt.column_int(1));
      row.functor = stmt.column_text(2);  // with its length: a NUL byte does not end the name
      row.ival = stmt.column_int(3);
      row.fval =
          row.kind == static_cast<int>(TermKind::kFloat) ? float_of(stmt, 4, 5) : stmt.column_double(4);
      renderer.rows_.emplace(stmt.column_int(0), std::move(row));
    }
    CRAMQ_RETURN_IF_ERROR(stmt.status().with_context("reading terms"));
  }
  {
    auto prepared = db.prepare("SELECT term, arg FROM term_args ORDER BY term, pos");
    if (!prepared) return prepared.status();
    Statement& stmt = *prepared;
    while (stmt.next()) {
      auto it = renderer.rows_.find(stmt.column_int(0));
      if (it == renderer.rows_.end()) {
        return Status::corruption("term_args names term " + std::to_string(stmt.column_int(0)) +
                                  ", which is not in terms");
      }
      it->second.args.push_back(stmt.column_int(1));
    }
    CRAMQ_RETURN_IF_ERROR(stmt.status().with_context("reading term_args"));
  }
  {
    auto prepared = db.prepare("SELECT term, x, y, z, qw, qx, qy, qz FROM term_poses");
    if (!prepared) return prepared.status();
    Statement& stmt = *prepared;
    while (stmt.next()) {
      auto it = renderer.rows_.find(stmt.column_int(0));
      if (it == renderer.rows_.end()) continue;  // a pose row without its term is harmless for export
      for (int i = 0; i < 7; ++i) it->second.pose[i] = stmt.column_double(i + 1);
      it->second.has_pose = true;
    }
    CRAMQ_RETURN_IF_ERROR(stmt.status().with_context("reading term_poses"));
  }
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
