#include "term_renderer.h"

#include <sqlite3.h>

#include "cramq/core/term.h"
#include "cramq/prolog/syntax.h"
#include "sqlite_util.h"

namespace cramq::prolog {

namespace {
// Terms nest a handful of levels; a deeper chain means an argument cycle, which the schema forbids.
constexpr int kMaxDepth = 10'000;
}  // namespace

Result<TermRenderer> TermRenderer::load(sqlite3* db) {
  TermRenderer renderer;
  {
    Statement stmt(db, "SELECT term, kind, functor, ival, fval FROM terms");
    if (!stmt.ok()) return stmt.error("reading terms");
    while (stmt.step()) {
      Row row;
      row.kind = sqlite3_column_int(stmt.get(), 1);
      if (const unsigned char* f = sqlite3_column_text(stmt.get(), 2))
        row.functor = reinterpret_cast<const char*>(f);
      row.ival = sqlite3_column_int64(stmt.get(), 3);
      row.fval = sqlite3_column_double(stmt.get(), 4);
      renderer.rows_.emplace(sqlite3_column_int64(stmt.get(), 0), std::move(row));
    }
    if (!stmt.done()) return stmt.error("reading terms");
  }
  {
    Statement stmt(db, "SELECT term, arg FROM term_args ORDER BY term, pos");
    if (!stmt.ok()) return stmt.error("reading term_args");
    while (stmt.step()) {
      auto it = renderer.rows_.find(sqlite3_column_int64(stmt.get(), 0));
      if (it == renderer.rows_.end()) {
        return Status::corruption("term_args names term " +
                                  std::to_string(sqlite3_column_int64(stmt.get(), 0)) +
                                  ", which is not in terms");
      }
      it->second.args.push_back(sqlite3_column_int64(stmt.get(), 1));
    }
    if (!stmt.done()) return stmt.error("reading term_args");
  }
  {
    Statement stmt(db, "SELECT term, x, y, z, qw, qx, qy, qz FROM term_poses");
    if (!stmt.ok()) return stmt.error("reading term_poses");
    while (stmt.step()) {
      auto it = renderer.rows_.find(sqlite3_column_int64(stmt.get(), 0));
      if (it == renderer.rows_.end()) continue;  // a pose row without its term is harmless for export
      for (int i = 0; i < 7; ++i) it->second.pose[i] = sqlite3_column_double(stmt.get(), i + 1);
      it->second.has_pose = true;
    }
    if (!stmt.done()) return stmt.error("reading term_poses");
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
