// corpus_gen: writes the second race corpus (corpus.h says how it differs from `cramq record`'s).
//
//   corpus_gen -o DIR [--seed S] [--episodes N] [--first K] [--tasks T]
//
// Writes episodes K .. K+N-1 of the corpus of seed S, one DIR/deep-S-<number>.cramlog each, every one
// with at least T tasks, and prints one line per episode and a total. The same arguments write the
// same files. Exit codes: 0 ok, 2 bad arguments, 3 a log could not be written.
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "corpus.h"

int main(int argc, char** argv) {
  CLI::App app{"Writes the deep-tree, per-episode-object race corpus (bench/corpus)"};
  cramq::bench::CorpusOptions options;
  std::string dir;
  app.add_option("-o,--output", dir, "directory for the .cramlog files")->required();
  app.add_option("--seed", options.seed, "corpus seed");
  app.add_option("--episodes", options.episodes, "number of episodes")->check(CLI::Range(1, 1'000'000));
  app.add_option("--first", options.first_episode, "number of the first episode")
      ->check(CLI::Range(0, 1'000'000'000));
  app.add_option("--tasks", options.min_tasks, "at least this many tasks per episode")
      ->check(CLI::Range(1, 10'000'000));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  auto shapes = cramq::bench::write_corpus(options, dir);
  if (!shapes.is_ok()) {
    std::fprintf(stderr, "corpus_gen: %s\n", shapes.status().to_string().c_str());
    return 3;
  }
  long long tasks = 0, objects = 0, poses = 0;
  int depth = 0;
  for (const auto& s : *shapes) {
    std::printf(
        "%s tasks %lld depth %d objects %d jobs %lld failures %lld occasions %lld zero-length %lld "
        "whole-episode %lld poses %lld designators %lld duration_s %.0f\n",
        s.name.c_str(), static_cast<long long>(s.tasks), s.max_depth, s.objects,
        static_cast<long long>(s.jobs), static_cast<long long>(s.failures),
        static_cast<long long>(s.occasions), static_cast<long long>(s.zero_length_intervals),
        static_cast<long long>(s.whole_episode_intervals), static_cast<long long>(s.pose_samples),
        static_cast<long long>(s.designators), static_cast<double>(s.duration_ns) / 1e9);
    tasks += s.tasks;
    objects += s.objects;
    poses += s.pose_samples;
    depth = std::max(depth, s.max_depth);
  }
  std::printf("total episodes %zu tasks %lld objects %lld poses %lld max_depth %d\n", shapes->size(), tasks,
              objects, poses, depth);
  return 0;
}
