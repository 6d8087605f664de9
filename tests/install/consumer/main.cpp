// Candidates for a car cruising along +x at 10 m/s, checked against values
// worked out by hand from docs/method.md. Exits 0 when all agree.
#include <cmath>
#include <cstdio>
#include <vector>

#include "predictor/mode_candidates.hpp"

namespace {

int failures = 0;

void expect_near(const char* what, double got, double want) {
  if (std::abs(got - want) > 1e-9) {
    std::printf("FAIL %s: got %.17g, expected %.17g\n", what, got, want);
    ++failures;
  }
}

}  // namespace

int main() {
  // q_i = (5 i, 0): every step 5 m in dt = 0.5 s, so v = 10, theta = 0, a = omega = 0
  // and the unicycle predicts each observation exactly (zero innovation).
  std::vector<trajfuse::Point2> history;
  for (int i = 0; i < 8; ++i) history.emplace_back(5.0 * i, 0.0);
  const trajfuse::CandidateGenerator generator{trajfuse::PredictorConfig{}};
  const trajfuse::CandidateSet set = generator.generate(history);

  expect_near("x_hat.px", set.state[0], 35.0);
  expect_near("x_hat.v", set.state[3], 10.0);
  // CV: 5 m a step from x_hat; the sixth point is 35 + 30.
  expect_near("CV end x", set.candidates[trajfuse::kCv](5, 0), 65.0);
  // Accel: a = max(a_rep, 1.5) = 1.5; the midpoint rule is exact for constant
  // acceleration, so after 3 s: 35 + 10 * 3 + 1.5 * 9 / 2 = 71.75.
  expect_near("Accel end x", set.candidates[trajfuse::kAccel](5, 0), 71.75);
  // Scores with a_rep = omega_rep = 0: CV 1.2, Accel/Decel -0.5/0.9, Left/Right -0.05/0.08.
  const double e_cv = std::exp(1.2), e_long = std::exp(-0.5 / 0.9), e_turn = std::exp(-0.05 / 0.08);
  expect_near("pi_CV", set.mode_probs[trajfuse::kCv], e_cv / (e_cv + 2 * e_long + 2 * e_turn));

  if (failures == 0) std::printf("consumer: installed trajfuse::predictor gives the hand-computed candidates\n");
  return failures == 0 ? 0 : 1;
}
