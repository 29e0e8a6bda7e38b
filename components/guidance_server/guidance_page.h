// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace nbv::components {

// The guidance page (web/guidance.html with web/guidance.js inline), compiled in.
std::string GuidancePageHtml();
// The page's three.js files: (route, file in Debian's libjs-three) pairs.
std::vector<std::pair<std::string, std::string>> GuidancePageScripts();

}  // namespace nbv::components
