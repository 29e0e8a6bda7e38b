// SPDX-License-Identifier: Apache-2.0
#pragma once

namespace nbv::viz {

// The browser viewer's own files (viz/web/), compiled into the binary so that a page can be
// written without the source tree: the HTML template (placeholders NBV_TITLE, <!--NBV_STYLE-->,
// <!--NBV_SCRIPTS-->), the script and the style sheet.
const char* ViewerHtmlTemplate();
const char* ViewerJs();
const char* ViewerCss();

}  // namespace nbv::viz
