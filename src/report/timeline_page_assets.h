// The timeline page's stylesheet and script (timeline_page_assets.cpp), inlined by render_timeline_html.
#pragma once

namespace cramq::report {

extern const char* const kTimelinePageStyle;
extern const char* const kTimelinePageScript;

}  // namespace cramq::report
