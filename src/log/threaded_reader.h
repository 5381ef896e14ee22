// A Reader that decodes on its own thread (ReaderOptions::decode_thread): a producer thread runs the
// ordinary Reader (file reads, CRCs, zstd, record decoding) and hands records over in batches through
// a bounded queue, so that the caller's work on one batch (an import writing SQLite) overlaps the
// decoding of the next. Internal to cramq_log; reader.h states the contract.
#pragma once

#include <functional>
#include <memory>

#include "cramq/log/reader.h"

namespace cramq::log::detail {

// `open_inner` opens, on the calling thread, the Reader that the producer thread then runs, with the
// Reporter it is given: that one queues the reports, and the caller's `reporter` hears them on the
// consuming thread, in file order, before the records that follow them.
using OpenInner = std::function<Result<std::unique_ptr<Reader>>(Reporter* reporter)>;
Result<std::unique_ptr<Reader>> decode_on_thread(const OpenInner& open_inner, Reporter* reporter);

}  // namespace cramq::log::detail
