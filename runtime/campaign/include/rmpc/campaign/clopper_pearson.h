// The exact (Clopper-Pearson) one-sided upper confidence bound on a probability from k events
// in n independent trials: the p at which seeing at most k events has probability 1 - confidence,
// the beta distribution's quantile B^-1(confidence; k + 1, n - k). With no event it is
// 1 - (1 - confidence)^(1/n), about 3/n at 95% (the "rule of three").
#pragma once

namespace rmpc::campaign {

// The regularised incomplete beta function I_x(a, b), a, b > 0, x in [0, 1].
double regularized_beta(double x, double a, double b);
// Its inverse in x: the q-quantile of Beta(a, b), q in [0, 1], to 1e-12.
double beta_quantile(double q, double a, double b);
// 0 <= k <= n, n >= 1, confidence in (0, 1); throws std::invalid_argument otherwise.
double clopper_pearson_upper(int k, int n, double confidence = 0.95);

}  // namespace rmpc::campaign
