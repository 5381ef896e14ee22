// The conventions every subcommand shares (docs/cli.md), defined once so that each command spells them
// the same way: -q/-v, -d/--db, --format and -o, `-` for standard input and output, colour, and the
// refusal to pour bulky output (SVG, HTML, Prolog) onto a terminal.
#pragma once

#include <functional>
#include <istream>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cramq/core/signal_cleanup.h"
#include "cramq/core/status.h"

namespace cramq::cli {

// `cramq SUBCOMMAND` in usage lines, and option names without CLI11's `{default}` decorations. Set on
// the top-level app before any subcommand is added (subcommands copy their parent's formatter).
std::shared_ptr<CLI::Formatter> make_formatter();

// -q/--quiet (only errors, and the records asked for) and -v/--verbose (one line per item as well).
struct Verbosity {
  bool quiet = false;
  bool verbose = false;
};
void add_verbosity(CLI::App& sub, Verbosity& verbosity);

// -d,--db DB, and the hidden old spelling --database so that scripts written for it keep working.
void add_database_option(CLI::App& sub, std::string& db, const std::string& description);

enum class RecordFormat { kTable, kCsv, kJson, kJsonl };

// --format table|csv|json|jsonl and, when `output_file`, -o,--output FILE (`-`: standard output).
struct RecordOutput {
  std::string format;  // "" = from -o's extension, else table
  std::string output;  // "" or "-": standard output
};
void add_record_output(CLI::App& sub, RecordOutput& output, bool output_file = true);

// The format: --format when given; else from -o's extension (.txt → table, .csv, .json, .jsonl or
// .ndjson); else table. InvalidArgument for an unknown --format or extension.
Result<RecordFormat> resolve_record_format(const RecordOutput& output);

// Whether standard output / standard error are terminals, whether to colour each (a terminal, no
// NO_COLOR, TERM not "dumb"; CLICOLOR_FORCE=1 forces it, NO_COLOR still wins), and the terminal's
// width (COLUMNS, else the terminal's, else 0 = unlimited). Read once by each command's setup, so that
// run_<cmd> called in-process sees plain output.
struct Terminal {
  bool stdout_tty = false;
  bool stderr_tty = false;
  bool colour_out = false;
  bool colour_err = false;
  std::size_t columns = 0;
};
Terminal detect_terminal();

enum class Colour { kRed, kGreen, kYellow, kBold, kDim };
// `text` in `colour` when `on`, else `text`.
std::string paint(bool on, Colour colour, const std::string& text);
// Colours the severity words of rendered diagnostics (`error[E...]`, `warning[W...]`, `error:`).
std::string paint_diagnostics(bool on, const std::string& text);

// SVG, HTML and Prolog are not for reading on a terminal: InvalidArgument "refusing to write WHAT to a
// terminal; give -o FILE, or -o - to write it here anyway" when `output` is empty and standard output
// is a terminal.
Status refuse_terminal(bool stdout_tty, const std::string& output, const std::string& what);

// Runs `write` into `path` (through OutputFile: complete or not at all) or, for "" and "-", into
// `out`. The status is the file's (IOError naming it); standard output is checked by run_cli.
Status write_output(const std::string& path, std::ostream& out,
                    const std::function<Status(std::ostream&)>& write);

// `-` as an input file: standard input read whole into a temporary file (removed with this object),
// so that commands that need a seekable file (a log's summary is at its end) accept a pipe.
class StdinFile {
 public:
  // IOError when standard input cannot be read or the temporary cannot be written.
  static Result<std::unique_ptr<StdinFile>> read(std::istream& in);
  ~StdinFile();
  StdinFile(const StdinFile&) = delete;
  StdinFile& operator=(const StdinFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  explicit StdinFile(std::string path) : path_(std::move(path)), signal_cleanup_(path_) {}
  std::string path_;
  SignalCleanup signal_cleanup_;  // removed on SIGINT, SIGTERM and SIGHUP too (a pipe that never ends)
};

// Replaces every occurrence of `from` in `text` by `to` (a temporary's path by "-" in messages).
std::string replace_all(std::string text, const std::string& from, const std::string& to);

}  // namespace cramq::cli
