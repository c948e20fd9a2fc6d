// The adaptation step that `adapt` and `calibrate --guide` share: adapt_model on a session, the
// adaptation file written when accepted (and the layer config pointed at it), one report.
#pragma once
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "estimator/model.h"
#include "motion/dataset.h"
#include "training/adapt.h"

namespace intentbody::cli {

struct AdaptRun {
    nlohmann::ordered_json report;  // model, data, date, method, lambdas, clips, frames, scores, seconds, accepted, out
    bool accepted = false;
};

// Adapts `base` (read from `model_path`) to `session` (described as `data` in the report), scored
// by the evaluator's MPJPE; writes `out` when accepted and sets "adaptation" in `config` (when
// not empty) to its absolute path.
AdaptRun adapt_and_save(const std::string& model_path, const Model& base, const std::vector<DatasetClip>& session,
                        const std::string& data, const std::string& out, const std::string& config,
                        const AdaptOptions& options = {});
// The report as text lines (what `adapt` prints without --json).
void print_adapt_run(const AdaptRun& run);

}  // namespace intentbody::cli
