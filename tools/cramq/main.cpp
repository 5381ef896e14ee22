#include <iostream>
#include <string>
#include <vector>

#include "cli.h"
#include "cramq/core/process_memory.h"

int main(int argc, char** argv) {
  cramq::prepare_process_heap();
  std::vector<std::string> args(argv, argv + argc);
  return cramq::cli::run_cli(args, std::cout, std::cerr);
}
