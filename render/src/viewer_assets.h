// The viewer page's sources (render/viewer/), compiled in by render/embed_assets.cmake.
#pragma once

namespace explora::render::assets {

extern const char* const page_html;   // the page, with the placeholders viewer_page.cpp fills
extern const char* const viewer_js;   // its one script
extern const char* const viewer_css;  // its style

}  // namespace explora::render::assets
