// cramq::btcpp — BehaviorTree.CPP 4's own log files as episodes (docs/btcpp.md).
//
// `.btlog` is what BT::FileLogger2 writes (one run), `.btdb`/`.db3` what BT::SqliteLogger writes (one
// run per Definitions session). Each run becomes one episode: every activation of a node (from leaving
// IDLE until its reset to IDLE) is a task, its parent the activation of its parent node in the tree XML
// running then; statuses, failures and port values follow the mapping in docs/btcpp.md. Goals and
// effects come from an optional mapping file (`--map`, parse_mapping). Never throws, never prints.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "cramq/core/status.h"
#include "cramq/source/episode_source.h"

namespace cramq::btcpp {

// A parsed mapping file: per node registration ID a goal template and effect templates.
struct Mapping;

// Parses a mapping file's text. InvalidArgument "NAME:LINE:COL: what" (with the line and a caret on the
// next two lines) for bad JSON, an unknown key, or a term template that does not parse.
Result<std::shared_ptr<const Mapping>> parse_mapping(std::string_view text, const std::string& name);
Result<std::shared_ptr<const Mapping>> load_mapping(const std::string& path);

// The file's runs as an EpisodeSource. `.btlog`: the file is read whole; a torn last transition is
// salvaged from (the episode is truncated). `.btdb`: every session is read in one read transaction;
// an unreadable database (not SQLite, damaged pages, missing tables) is a Corruption error and nothing
// of it is imported. A hot rollback journal beside it (the writer crashed mid-transaction) is applied
// to a private copy, as SQLite would on the next write, so that only committed transitions are read.
Result<std::unique_ptr<source::EpisodeSource>> open_btlog(const std::string& path,
                                                          std::shared_ptr<const Mapping> mapping);
Result<std::unique_ptr<source::EpisodeSource>> open_btdb(const std::string& path,
                                                         std::shared_ptr<const Mapping> mapping);

}  // namespace cramq::btcpp
