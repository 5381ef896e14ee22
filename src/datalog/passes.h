// The compiler passes after lex/parse, each in its own file, run in order by compile() (compiler.cpp).
#pragma once

#include <string>
#include <vector>

#include "ast.h"
#include "diagnostics.h"
#include "program.h"

namespace cramq::datalog {

// A parsed unit: a library file, a loaded rule file, or the program being run.
struct Unit {
  Program program;
  bool is_main = false;  // only the main unit may contain a query
  bool library = false;  // from the installed library (NamedText::library), or included by it
};

struct CsvRelation {
  std::string name;
  int arity = 0;
  std::string path;
  std::vector<Type> types;  // per column, fact_column_type of its values
};

// Pass 3, resolve: collects predicates, binds each atom to a built-in or a user predicate (arity,
// did-you-mean), synthesizes closures and the query rule. `print_predicate` is RunOptions::predicate.
void resolve(const std::vector<const Unit*>& units, const std::vector<CsvRelation>& csv,
             const std::string& print_predicate, ResolvedProgram& out, DiagnosticSink& sink);

// Pass 4, check: types, episodes, safety (schedules each body), stratification.
void check(ResolvedProgram& program, DiagnosticSink& sink);

// The resolved program, with each rule's literal order and (after plan) its estimated rows.
std::string dump_resolved(const ResolvedProgram& program);
// An estimated row count as the dumps and --explain print it (integers from 10 on, else 2 digits).
std::string format_estimate(double rows);

}  // namespace cramq::datalog
