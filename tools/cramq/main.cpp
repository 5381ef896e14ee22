#include <unistd.h>

#include <iostream>
#include <string>
#include <vector>

#include "cli.h"
#include "cramq/core/process_memory.h"
#include "output.h"

int main(int argc, char** argv) {
  cramq::prepare_process_heap();
  std::vector<std::string> args(argv, argv + argc);
  // Standard output through a buffer that keeps the first write error, so that run_cli can report a
  // full disk or /dev/full with its reason (#14 item 11); std::cin stays tied to it for the repl.
  cramq::cli::FdOutputBuffer stdout_buffer(STDOUT_FILENO, ::isatty(STDOUT_FILENO) == 1);
  std::streambuf* original = std::cout.rdbuf(&stdout_buffer);
  const int code = cramq::cli::run_cli(args, std::cout, std::cerr);
  std::cout.flush();
  std::cout.rdbuf(original);
  return code;
}
