// The hash-cons key of a term: the bytes that identify it in the database's `terms` table (the UNIQUE
// `terms.key`, docs/schema.md "The hash-cons key"). The importer interns terms by it; the query engine
// finds a program's constants by it, one index seek per term. Compound keys hold the database ids of
// the arguments, so a compound is keyed once its arguments are.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "cramq/core/term.h"

namespace cramq {

std::string atom_key(TermKind kind, std::string_view name);  // kAtom, kString
std::string integer_key(std::int64_t value);
std::string float_key(double value);
std::string compound_key(std::string_view functor, const std::vector<std::int64_t>& args);
std::string designator_key(std::int64_t episode, std::uint64_t log_id);
std::string pose_key(const Pose& pose);

}  // namespace cramq
