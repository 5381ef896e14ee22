#include "conventions.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "output.h"

namespace cramq::cli {
namespace {

class CramqFormatter final : public CLI::Formatter {
 public:
  // CLI11 shows a flag's default value in its name (`--no-poses{false}`): not for readers.
  std::string make_option_name(const CLI::Option* opt, bool is_positional) const override {
    std::string name = CLI::Formatter::make_option_name(opt, is_positional);
    for (std::size_t open = name.find('{'); open != std::string::npos; open = name.find('{', open)) {
      const std::size_t close = name.find('}', open);
      if (close == std::string::npos) break;
      name.erase(open, close - open + 1);
    }
    return name;
  }
};

bool env_set(const char* name) {
  const char* value = std::getenv(name);
  return value != nullptr && value[0] != '\0';
}

}  // namespace

std::shared_ptr<CLI::Formatter> make_formatter() {
  auto formatter = std::make_shared<CramqFormatter>();
  formatter->column_width(32);
  return formatter;
}

void add_verbosity(CLI::App& sub, Verbosity& verbosity) {
  sub.add_flag("-q,--quiet", verbosity.quiet, "Print only errors and the output asked for");
  sub.add_flag("-v,--verbose", verbosity.verbose, "Print a line for every item as well");
}

void add_database_option(CLI::App& sub, std::string& db, const std::string& description) {
  sub.add_option("-d,--db", db, description);
  // The spelling `import` used before docs/cli.md: hidden, kept for scripts.
  sub.add_option("--database", db, "")->group("");
}

void add_record_output(CLI::App& sub, RecordOutput& output, bool output_file) {
  sub.add_option("--format", output.format,
                 output_file ? "table, csv, json or jsonl (default: from -o's extension, else table)"
                             : "table (default), csv, json or jsonl")
      ->type_name("FORMAT");
  if (output_file) {
    sub.add_option("-o,--output", output.output,
                   "Write the records to FILE (.txt, .csv, .json, .jsonl) instead of standard output")
        ->type_name("FILE");
  }
}

Result<RecordFormat> resolve_record_format(const RecordOutput& output) {
  auto named = [](const std::string& name) -> Result<RecordFormat> {
    if (name == "table") return RecordFormat::kTable;
    if (name == "csv") return RecordFormat::kCsv;
    if (name == "json") return RecordFormat::kJson;
    if (name == "jsonl") return RecordFormat::kJsonl;
    return Status::invalid_argument("unknown --format `" + name + "` (table, csv, json, jsonl)");
  };
  if (!output.format.empty()) return named(output.format);
  if (output.output.empty() || output.output == "-") return RecordFormat::kTable;
  const std::string extension = std::filesystem::path(output.output).extension().string();
  if (extension == ".txt") return RecordFormat::kTable;
  if (extension == ".csv") return RecordFormat::kCsv;
  if (extension == ".json") return RecordFormat::kJson;
  if (extension == ".jsonl" || extension == ".ndjson") return RecordFormat::kJsonl;
  return Status::invalid_argument(output.output + ": unknown extension `" + extension +
                                  "` (.txt, .csv, .json, .jsonl; or give --format)");
}

Terminal detect_terminal() {
  Terminal t;
  t.stdout_tty = ::isatty(STDOUT_FILENO) == 1;
  t.stderr_tty = ::isatty(STDERR_FILENO) == 1;
  const char* term = std::getenv("TERM");
  const bool dumb = term != nullptr && std::string(term) == "dumb";
  const bool force =
      std::getenv("CLICOLOR_FORCE") != nullptr && std::string(std::getenv("CLICOLOR_FORCE")) != "0";
  const bool allowed = !env_set("NO_COLOR");
  t.colour_out = allowed && (force || (t.stdout_tty && !dumb));
  t.colour_err = allowed && (force || (t.stderr_tty && !dumb));
  if (const char* columns = std::getenv("COLUMNS"); columns != nullptr && std::atoi(columns) > 0) {
    t.columns = static_cast<std::size_t>(std::atoi(columns));
  } else if (t.stdout_tty) {
    winsize size{};
    if (::ioctl(STDOUT_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > 0) t.columns = size.ws_col;
  }
  return t;
}

std::string paint(bool on, Colour colour, const std::string& text) {
  if (!on || text.empty()) return text;
  const char* code = "";
  switch (colour) {
    case Colour::kRed:
      code = "\x1b[31m";
      break;
    case Colour::kGreen:
      code = "\x1b[32m";
      break;
    case Colour::kYellow:
      code = "\x1b[33m";
      break;
    case Colour::kBold:
      code = "\x1b[1m";
      break;
    case Colour::kDim:
      code = "\x1b[2m";
      break;
  }
  return code + text + "\x1b[0m";
}

std::string paint_diagnostics(bool on, const std::string& text) {
  if (!on) return text;
  std::string result;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    for (const auto& [word, colour] : {std::pair{std::string("error"), Colour::kRed},
                                       std::pair{std::string("warning"), Colour::kYellow}}) {
      // `file:1:2: error[E001]: ...` or `error: ...`: the severity up to its colon.
      const std::size_t at = line.find(": " + word);
      const std::size_t start = line.rfind(word, 0) == 0 ? 0 : at == std::string::npos ? at : at + 2;
      if (start == std::string::npos) continue;
      const std::size_t colon = line.find(':', start);
      if (colon == std::string::npos) continue;
      line =
          line.substr(0, start) + paint(true, colour, line.substr(start, colon - start)) + line.substr(colon);
      break;
    }
    result += line;
    if (end < text.size()) result += '\n';
    pos = end + 1;
  }
  return result;
}

Status refuse_terminal(bool stdout_tty, const std::string& output, const std::string& what) {
  if (!output.empty() || !stdout_tty) return Status::ok();
  return Status::invalid_argument("refusing to write " + what +
                                  " to a terminal; give -o FILE, or -o - to write it here anyway");
}

Status write_output(const std::string& path, std::ostream& out,
                    const std::function<Status(std::ostream&)>& write) {
  if (path.empty() || path == "-") return write(out);
  auto file = OutputFile::create(path);
  if (!file) return file.status();
  Status written = write((*file)->stream());
  // A failed write names the file (commit); another error is the writer's own.
  if (!written && (*file)->stream().good()) return written;
  Status committed = (*file)->commit();
  return committed ? written : committed;
}

Result<std::unique_ptr<StdinFile>> StdinFile::read(std::istream& in) {
  static std::atomic<int> counter{0};
  const char* dir = std::getenv("TMPDIR");
  const std::filesystem::path base = dir != nullptr && dir[0] != '\0' ? dir : "/tmp";
  const std::string path =
      (base / ("cramq-stdin-" + std::to_string(::getpid()) + "-" + std::to_string(counter++))).string();
  std::unique_ptr<StdinFile> file(new StdinFile(path));
  std::ofstream spool(path, std::ios::binary | std::ios::trunc);
  if (!spool) return Status::io_error("standard input: cannot create a temporary file in " + base.string());
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) spool.write(buffer, in.gcount());
  if (in.bad()) return Status::io_error("standard input: cannot read");
  spool.close();
  if (!spool) return Status::io_error("standard input: cannot write a temporary copy to " + base.string());
  return file;
}

StdinFile::~StdinFile() {
  std::error_code ec;
  std::filesystem::remove(path_, ec);
}

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  if (from.empty()) return text;
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

}  // namespace cramq::cli
