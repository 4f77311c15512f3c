// Least-squares identification: exact recovery from noise-free samples, the reported standard errors against the
// spread of estimates over many noisy runs (coverage), the covariance against the normal equations, and the
// errors for a singular excitation and bad samples.
#include <catch2/catch.hpp>
#include <nrplanar/identification.hpp>
#include <nrplanar/rnea.hpp>

#include "harness.hpp"

using namespace harness;
using nrplanar::Friction;
using nrplanar::Modeld;

namespace {
/// k random states of the model and their exact torques, one sample per row.
struct Samples {
  MatX q, qd, qdd, tau;
};
Samples random_samples(const Modeld& model, int k, std::mt19937& rng) {
  const int n = model.n();
  Samples s{MatX(k, n), MatX(k, n), MatX(k, n), MatX(k, n)};
  nrplanar::Data<double> data(model);
  for (int i = 0; i < k; ++i) {
    s.q.row(i) = uniform(n, -3.2, 3.2, rng);
    s.qd.row(i) = uniform(n, -2, 2, rng);
    s.qdd.row(i) = uniform(n, -5, 5, rng);
    s.tau.row(i) = nrplanar::rnea(model, data, VecX(s.q.row(i)), VecX(s.qd.row(i)), VecX(s.qdd.row(i)));
  }
  return s;
}
}  // namespace

TEST_CASE("noise-free samples give the true base parameters") {
  std::mt19937 rng(1);
  for (int n : {1, 2, 4, 7})
    for (bool gravity : {true, false}) {
      const Modeld r = random_model(n, rng);
      const Modeld model(r.L(), r.Lc(), r.m(), r.I(), r.B(), r.m_load(), gravity ? r.g0() : 0.0);
      const Samples s = random_samples(model, 60, rng);
      nrplanar::RegressorData<double> rd(model);
      const VecX truth = nrplanar::base_parameters(model, rd);
      const auto id = nrplanar::identify(model, s.q, s.qd, s.qdd, s.tau);
      INFO("n = " << n << ", gravity " << gravity << ", condition " << id.condition);
      CHECK(id.names == rd.base_names());
      CHECK(id.samples == 60);
      CHECK(close(id.theta, truth, 1e-9, "identify, noise-free, vs base_parameters"));
      CHECK(id.sigma < 1e-12 * s.tau.cwiseAbs().maxCoeff());
    }
}

TEST_CASE("noisy samples: the estimates fall within the reported standard errors, which match their spread") {
  std::mt19937 rng(2);
  const Modeld r = random_model(3, rng);
  const MatX B = r.B().diagonal().asDiagonal();
  const Modeld model(r.L(), r.Lc(), r.m(), r.I(), B, r.m_load(), r.g0());
  nrplanar::RegressorData<double> rd(model);
  const VecX truth = nrplanar::base_parameters(model, rd);
  const Samples s = random_samples(model, 100, rng);
  const double noise = 0.05;  // N m
  std::normal_distribution<double> gauss(0.0, noise);
  const int runs = 200;
  VecX z2 = VecX::Zero(truth.size());
  double worst = 0, sigma_mean = 0;
  VecX se_first;
  for (int run = 0; run < runs; ++run) {
    const MatX tau = s.tau + MatX::NullaryExpr(s.tau.rows(), s.tau.cols(), [&]() { return gauss(rng); });
    const auto id = nrplanar::identify(model, Friction::diagonal, s.q, s.qd, s.qdd, tau);
    const VecX z = (id.theta - truth).cwiseQuotient(id.std_error);
    worst = std::max(worst, z.cwiseAbs().maxCoeff());
    z2 += z.cwiseAbs2();
    sigma_mean += id.sigma / runs;
    if (run == 0) {
      se_first = id.std_error;
      // the covariance by the normal equations: sigma^2 (W^T W)^-1
      MatX W(s.q.rows() * 3, rd.pb);
      for (int i = 0; i < s.q.rows(); ++i)
        W.middleRows(3 * i, 3) = nrplanar::base_regressor(model, rd, VecX(s.q.row(i)), VecX(s.qd.row(i)), VecX(s.qdd.row(i)));
      const MatX C = id.sigma * id.sigma * MatX((W.transpose() * W).inverse());
      CHECK(close(id.covariance, C, 1e-8, "covariance vs normal equations"));
      const VecX theta_ne = (W.transpose() * W).ldlt().solve(W.transpose() * Eigen::Map<const VecX>(MatX(tau.transpose()).data(), tau.size()));
      CHECK(close(id.theta, theta_ne, 1e-8, "estimate vs normal equations"));
    }
  }
  z2 /= runs;
  std::printf("noisy identification, %d runs: max |error|/stderr %.2f, mean (error/stderr)^2 per parameter %s, "
              "mean sigma %.4f (true %.4f)\n", runs, worst, [&] {
                std::string t;
                for (int j = 0; j < z2.size(); ++j) t += nrplanar::detail::num(z2(j)) + " ";
                return t;
              }().c_str(), sigma_mean, noise);
  CHECK(worst < 4.5);                                  // 200 runs x 9 parameters: |z| > 4.5 has probability 1e-5 each
  CHECK(z2.mean() == Approx(1.0).margin(0.15));        // unit variance of the normalised errors
  CHECK(z2.maxCoeff() < 1.6);                          // per parameter: chi^2_200 / 200 < 1.4 at 99.8 %
  CHECK(sigma_mean == Approx(noise).epsilon(0.02));    // the residual sigma estimates the noise
}

TEST_CASE("a static run cannot identify the inertias or the friction: ExcitationError names them") {
  std::mt19937 rng(3);
  const Modeld model = random_model(3, rng);
  Samples s = random_samples(model, 40, rng);
  s.qd.setZero();
  s.qdd.setZero();
  nrplanar::Data<double> data(model);
  for (int i = 0; i < 40; ++i) s.tau.row(i) = nrplanar::gravity(model, data, VecX(s.q.row(i)));
  try {
    nrplanar::identify(model, Friction::diagonal, s.q, s.qd, s.qdd, s.tau);
    FAIL("no ExcitationError");
  } catch (const nrplanar::ExcitationError& e) {
    CHECK(e.unexcited() == std::vector<std::string>{"ZZR[0]", "ZZR[1]", "ZZR[2]", "B[0,0]", "B[1,1]", "B[2,2]"});
    CHECK_THAT(e.what(), Catch::Contains("does not identify ZZR[0], ZZR[1], ZZR[2], B[0,0], B[1,1], B[2,2]") &&
                             Catch::Contains("rank 3 of 9"));
  }
  // in a horizontal plane at constant joint velocities nothing shows the inertias about the joints
  const Modeld flat(model.L(), model.Lc(), model.m(), model.I(), model.B(), model.m_load(), 0.0);
  nrplanar::Data<double> fdata(flat);
  Samples c = random_samples(flat, 40, rng);
  c.qdd.setZero();
  for (int i = 0; i < 40; ++i) c.tau.row(i) = nrplanar::rnea(flat, fdata, VecX(c.q.row(i)), VecX(c.qd.row(i)), VecX(c.qdd.row(i)));
  try {
    nrplanar::identify(flat, Friction::full, c.q, c.qd, c.qdd, c.tau);
    FAIL("no ExcitationError");
  } catch (const nrplanar::ExcitationError& e) {
    CHECK(e.unexcited() == std::vector<std::string>{"ZZR[0]", "ZZR[1]", "ZZR[2]"});
  }
}

TEST_CASE("bad samples get a clear error") {
  std::mt19937 rng(4);
  const Modeld model = random_model(2, rng);
  Samples s = random_samples(model, 10, rng);
  CHECK_THROWS_WITH(nrplanar::identify(model, s.q, s.qd, s.qdd, MatX(s.tau.topRows(9))), "tau: expected shape (10, 2), got (9, 2)");
  s.tau(3, 1) = std::nan("");
  CHECK_THROWS_WITH(nrplanar::identify(model, s.q, s.qd, s.qdd, s.tau), "tau[3,1]: must be finite, got nan");
  CHECK_THROWS_WITH(nrplanar::identify(model, s.q.topRows(3), s.qd.topRows(3), s.qdd.topRows(3), s.tau.topRows(3)),
                    Catch::Contains("needs more than 7 equations"));
}
