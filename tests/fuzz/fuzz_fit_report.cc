// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the reader of a fit's report.json that `subsim predict` takes (the fitted
// vehicle it then looks for beside the report is missing here, which is a clear error too).
#include <cmath>

#include "fuzz_common.h"
#include "sensitivity/predict.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& p = subsim::fuzz::write_input(data, size, ".json");
  subsim::fuzz::expect_clean([&] {
    const subsim::FitPosterior post = subsim::load_fit_posterior(p);
    subsim::fuzz::check(post.names.size() == post.estimate.size() && post.covariance.size() == post.names.size(),
                        "one estimate and one covariance row per drawn coefficient");
    for (const auto& row : post.covariance)
      for (double x : row) subsim::fuzz::check(std::isfinite(x), "finite covariance");
  });
  return 0;
}
