// Pass 2, parse: tokens -> Program (AST with source spans). On a syntax error the parser reports it,
// skips to the end of the clause (the next `.`) and goes on, so one run reports every broken clause.
#pragma once

#include <string>
#include <vector>

#include "ast.h"
#include "diagnostics.h"
#include "lexer.h"

namespace cramq::datalog {

Program parse(const std::vector<Token>& tokens, DiagnosticSink& sink);
// Parses one constant term (a CSV field); nullopt with a diagnostic when it is not a ground term.
std::optional<Expr> parse_constant(const std::vector<Token>& tokens, DiagnosticSink& sink);

std::string expr_to_string(const Expr& e);
std::string atom_to_string(const Atom& a);
std::string literal_to_string(const Literal& l);
std::string clause_to_string(const Clause& c);
std::string dump_program(const Program& p);

}  // namespace cramq::datalog
