#include "als/blocks/alpha_beta_gamma_filter.hpp"

#include "als/blocks/parameter_error.hpp"

namespace als {

void AlphaBetaGammaFilter::Params::validate() const {
  // Per-sample weights: outside (0, 2) the recursions of eqs 3–4 diverge even
  // before the loop closes.
  require_open("alpha", alpha, 0.0, 2.0);
  require_open("beta", beta, 0.0, 2.0);
  require_closed("gamma", gamma, 0.0, 1.999999);
}

AlphaBetaGammaFilter::AlphaBetaGammaFilter(const Params& params, double dt_s)
    : params_(params), dt_s_(dt_s), inv_dt_(1.0 / dt_s),
      alpha_(params.alpha), beta_(params.beta), gamma_(params.gamma) {
  params.validate();
  require_open_closed("dt_s", dt_s, 0.0, 10.0);
}

}  // namespace als
