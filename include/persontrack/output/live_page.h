// The live view's page (src/output/live_page.html), embedded in the binary at build time: the
// daemon serves it from memory and it loads nothing from anywhere else.
#pragma once

#include <string>

namespace persontrack::output {

const std::string& live_page_html();

}  // namespace persontrack::output
