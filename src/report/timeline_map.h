// The robot's path map on the timeline page (timeline_map.cpp).
#pragma once

#include <string>
#include <vector>

#include "cramq/report/timeline.h"

namespace cramq::report {

// An inline <svg class="map"> and the path samples as JSON for the page's cursor; a short paragraph
// when the episode has no robot path.
std::string render_path_map(const EpisodeData& episode, const std::vector<FailureRoute>& routes);

}  // namespace cramq::report
