// cramq::source — files that hold episodes, whatever wrote them.
//
// The importer consumes one stream of records per episode (a log::Reader). An EpisodeSource is a file
// that holds one or more episodes: a cramq log holds one; a BehaviorTree.CPP `.btlog` one; a `.btdb`
// one per Definitions session. open_source() chooses the reader by the file's name, so store/ imports
// any of them without knowing their formats. A source reads and checks the whole file when it is
// opened: a file that cannot be read whole (a damaged SQLite file) is an error there, before any
// episode is imported. Never throws, never prints.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "cramq/core/status.h"
#include "cramq/log/reader.h"

namespace cramq::btcpp {
struct Mapping;
}

namespace cramq::source {

struct SourceOptions {
  // Goals and effects of behaviour-tree nodes (`cramq import --map`); null: tasks, statuses and
  // failures only.
  std::shared_ptr<const btcpp::Mapping> bt_mapping;
  // A cramq log is decoded on a thread of its own (log::ReaderOptions::decode_thread).
  bool decode_thread = false;
};

class EpisodeSource {
 public:
  virtual ~EpisodeSource() = default;
  virtual std::size_t episodes() const = 0;
  // Episode `index` as records. `reporter` (may be null, must outlive the reader) hears of damage.
  virtual Result<std::unique_ptr<log::Reader>> open(std::size_t index, log::Reporter* reporter) = 0;
  // What the import summary should say about episode `index` beyond the reader's own damage reports
  // (tasks left open, port references left unresolved), one line each. Valid after open(index).
  virtual std::vector<std::string> notes(std::size_t index) const = 0;
};

// True for the file names open_source() reads: *.cramlog, *.btlog, *.btdb, *.db3.
bool is_episode_file(const std::string& path);
// True for the behaviour-tree SQLite files (*.btdb, *.db3): SQLite files that are not cramq databases.
bool is_foreign_database(const std::string& path);

// Errors: NotFound, IOError, Corruption (not such a file, damaged), NotSupported; messages start with
// the path.
Result<std::unique_ptr<EpisodeSource>> open_source(const std::string& path,
                                                   const SourceOptions& options = {});

}  // namespace cramq::source
