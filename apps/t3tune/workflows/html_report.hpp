// report.html of the main job: one self-contained page, readable offline — every PNG artefact embedded as a
// data URI, the small CSV artefacts (identification table, Table 2) as HTML tables, the model-to-truth gap of
// the identified estimator, the printed report, and a relative link to every artefact.
//
//   MainJobReport r = RunMainJob(o);
//   WriteHtmlReport(o.out_dir, r);        // writes OUT/report.html atomically and returns its path
#pragma once

#include <string>

#include "workflows/main_job.hpp"

namespace t3tune {

// `out_dir` is the main job's output directory; artefact paths under it are linked relative to it.
std::string WriteHtmlReport(const std::string& out_dir, const MainJobReport& report);

// Helpers, exposed for tests.
std::string HtmlEscape(const std::string& text);
std::string Base64Encode(const std::string& bytes);

}  // namespace t3tune
