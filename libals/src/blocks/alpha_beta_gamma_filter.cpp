#include "als/blocks/alpha_beta_gamma_filter.hpp"

namespace als {

void AlphaBetaGammaParams::validate() const {
  // Per-sample weights: outside (0, 2) the recursions of eqs 3–4 diverge even
  // before the loop closes.
  require_open("alpha", alpha, 0.0, 2.0);
  require_open("beta", beta, 0.0, 2.0);
  require_closed("gamma", gamma, 0.0, 1.999999);
}

}  // namespace als
