// The writer over a caller's Sink (file_sink.h): how the tests inject write errors (a sink that fails
// at byte N) and check that what reached "disk" is a prefix the Reader salvages. Internal to cramq_log.
#pragma once

#include <memory>

#include "cramq/log/writer.h"
#include "file_sink.h"

namespace cramq::log::detail {

// Writer::open without the file: the same argument checks, then the header goes to `sink`.
Result<std::unique_ptr<Writer>> open_writer_with_sink(const WriterOptions& options,
                                                      const EpisodeInfo& episode, std::unique_ptr<Sink> sink);

}  // namespace cramq::log::detail
