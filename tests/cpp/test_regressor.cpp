// The regressors against rnea (tau = Y theta = Yb theta_b), the regrouping identity Y = Yb K, the minimality of the
// base parameters (ranks of stacked regressors), the one-link closed form, fixed N, float and AutoDiff (against the
// analytic rnea_derivatives), and the errors.
#include <catch2/catch.hpp>
#include <nrplanar/derivatives.hpp>
#include <nrplanar/regressor.hpp>
#include <nrplanar/rnea.hpp>
#include <nrplanar/scalar/op_counter.hpp>

#include "harness.hpp"

using namespace harness;
using nrplanar::Data;
using nrplanar::Friction;
using nrplanar::Modeld;
using nrplanar::RegressorData;

namespace {

/// The random model with its friction reduced to `f` (none, its diagonal, or the full SPD matrix) and gravity on/off.
Modeld variant(const Modeld& m, Friction f, bool gravity) {
  const MatX B = f == Friction::none ? MatX::Zero(m.n(), m.n())
                 : f == Friction::diagonal ? MatX(m.B().diagonal().asDiagonal())
                                           : MatX(m.B());
  return Modeld(m.L(), m.Lc(), m.m(), m.I(), B, m.m_load(), gravity ? m.g0() : 0.0);
}

constexpr Friction frictions[] = {Friction::none, Friction::diagonal, Friction::full};
const char* name(Friction f) { return f == Friction::none ? "none" : f == Friction::diagonal ? "diagonal" : "full"; }

/// Singular values of the stacked base (or standard) regressor of `samples` random states, columns scaled to unit
/// norm so that the rank does not depend on the parameters' units (a column that is identically zero stays zero).
VecX stacked_singular_values(const Modeld& model, Friction f, bool base, int samples, std::mt19937& rng) {
  RegressorData<double> rd(model, f);
  const int n = model.n(), cols = base ? rd.pb : rd.p;
  MatX W(samples * n, cols);
  for (int k = 0; k < samples; ++k) {
    const VecX q = uniform(n, -3.2, 3.2, rng), qd = uniform(n, -2, 2, rng), qdd = uniform(n, -5, 5, rng);
    if (base)
      W.middleRows(k * n, n) = nrplanar::base_regressor(model, rd, q, qd, qdd);
    else
      W.middleRows(k * n, n) = nrplanar::regressor(model, rd, q, qd, qdd);
  }
  const VecX norms = W.colwise().norm().unaryExpr([](double c) { return c > 0 ? c : 1.0; });  // M[0] is 0
  return Eigen::JacobiSVD<MatX>(W * norms.cwiseInverse().asDiagonal()).singularValues();
}

}  // namespace

TEST_CASE("Y theta and Yb theta_b equal rnea, n = 1..100, every friction layout, with and without gravity") {
  std::mt19937 rng(1);
  for (int n : sizes)
    for (Friction f : frictions)
      for (bool gravity : {true, false})
        for (int trial = 0; trial < 2; ++trial) {
          const Modeld model = variant(random_model(n, rng), f, gravity);
          Data<double> data(model);
          RegressorData<double> rd(model);
          const VecX q = uniform(n, -3.2, 3.2, rng), qd = uniform(n, -2, 2, rng), qdd = uniform(n, -5, 5, rng);
          const VecX tau = nrplanar::rnea(model, data, q, qd, qdd);
          INFO("n = " << n << ", friction " << name(f) << ", gravity " << gravity);
          REQUIRE(rd.pb == 2 * n - (gravity ? 0 : 1) + rd.nf);
          const VecX Yth = nrplanar::regressor(model, rd, q, qd, qdd) * nrplanar::standard_parameters(model, rd);
          const VecX Ybth = nrplanar::base_regressor(model, rd, q, qd, qdd) * nrplanar::base_parameters(model, rd);
          CHECK(close(Yth, tau, 1e-12, "Y theta vs rnea"));
          CHECK(close(Ybth, tau, 1e-12, "Yb theta_b vs rnea"));
        }
}

TEST_CASE("a wider friction layout than the model's B still reproduces rnea (the extra entries are 0)") {
  std::mt19937 rng(2);
  for (int n : {1, 4, 9}) {
    const Modeld model = variant(random_model(n, rng), Friction::diagonal, true);
    Data<double> data(model);
    RegressorData<double> rd(model, Friction::full);
    const VecX q = uniform(n, -3.2, 3.2, rng), qd = uniform(n, -2, 2, rng), qdd = uniform(n, -5, 5, rng);
    const VecX tau = nrplanar::rnea(model, data, q, qd, qdd);
    CHECK(close(VecX(nrplanar::base_regressor(model, rd, q, qd, qdd) * nrplanar::base_parameters(model, rd)), tau,
                1e-12, "Yb theta_b vs rnea, full layout of a diagonal B"));
  }
}

TEST_CASE("the regrouping identity Y = Yb K holds at every state, and K theta = theta_b") {
  std::mt19937 rng(3);
  for (int n : {1, 2, 3, 6, 12})
    for (Friction f : frictions)
      for (bool gravity : {true, false}) {
        const Modeld model = variant(random_model(n, rng), f, gravity);
        RegressorData<double> rd(model);
        const MatX K = nrplanar::base_map(model, rd);
        REQUIRE(K.rows() == rd.pb);
        REQUIRE(K.cols() == rd.p);
        CHECK(close(VecX(K * nrplanar::standard_parameters(model, rd)), VecX(nrplanar::base_parameters(model, rd)),
                    1e-14, "K theta vs theta_b"));
        for (int trial = 0; trial < 3; ++trial) {
          const VecX q = uniform(n, -3.2, 3.2, rng), qd = uniform(n, -2, 2, rng), qdd = uniform(n, -5, 5, rng);
          const MatX Y = nrplanar::regressor(model, rd, q, qd, qdd);
          const MatX Yb = nrplanar::base_regressor(model, rd, q, qd, qdd);
          INFO("n = " << n << ", friction " << name(f) << ", gravity " << gravity);
          CHECK(close(MatX(Yb * K), Y, 1e-13, "Yb K vs Y"));
        }
      }
}

TEST_CASE("the base parameters are minimal: rank of the stacked regressors, n = 1..10") {
  std::mt19937 rng(4);
  for (int n = 1; n <= 10; ++n)
    for (Friction f : frictions)
      for (bool gravity : {true, false}) {
        const Modeld model = variant(random_model(n, rng), f, gravity);
        const RegressorData<double> rd(model);
        const int samples = 3 * rd.p / n + 5;  // many more equations than unknowns
        INFO("n = " << n << ", friction " << name(f) << ", gravity " << gravity << ", pb = " << rd.pb);
        // Yb has full column rank: no base parameter is a combination of the others ...
        const VecX sb = stacked_singular_values(model, f, true, samples, rng);
        CHECK(sb(rd.pb - 1) / sb(0) > 1e-6);
        // ... and the standard regressor has rank pb: the regrouping found every dependency.
        const VecX s = stacked_singular_values(model, f, false, samples, rng);
        CHECK(s(rd.pb - 1) / s(0) > 1e-6);
        if (rd.p > rd.pb) CHECK(s(rd.pb) / s(0) < 1e-13);
        std::printf("n = %2d  friction %-8s gravity %d: p = %3d standard, pb = %3d base parameters; scaled singular "
                    "values: Yb min/max %.1e, Y (pb+1)th/max %.1e\n",
                    n, name(f), int(gravity), rd.p, rd.pb, sb(rd.pb - 1) / sb(0), rd.p > rd.pb ? s(rd.pb) / s(0) : 0.0);
      }
}

TEST_CASE("one link: Yb is the pendulum's [qdd, g0 cos q, qd]") {
  const auto v = [](double x) { return Eigen::Matrix<double, 1, 1>(x); };
  const Modeld model(v(0.7), v(0.3), v(2.0), v(0.05), v(0.4), 0.5, 9.81);
  RegressorData<double> rd(model);
  const double q = 0.4, qd = -1.3, qdd = 2.1;
  const MatX Yb = nrplanar::base_regressor(model, rd, v(q), v(qd), v(qdd));
  REQUIRE(Yb.cols() == 3);
  CHECK(Yb(0, 0) == Approx(qdd).epsilon(1e-15));
  CHECK(Yb(0, 1) == Approx(9.81 * std::cos(q)).epsilon(1e-15));
  CHECK(Yb(0, 2) == qd);
  const VecX th = nrplanar::base_parameters(model, rd);
  CHECK(th(0) == Approx(0.05 + 2.0 * 0.09 + 0.5 * 0.49).epsilon(1e-15));  // I + m Lc^2 + m_load L^2
  CHECK(th(1) == Approx(2.0 * 0.3 + 0.5 * 0.7).epsilon(1e-15));          // m Lc + m_load L
  CHECK(th(2) == 0.4);
  CHECK(rd.base_names() == std::vector<std::string>{"ZZR[0]", "MXR[0]", "B[0,0]"});
}

TEST_CASE("two links: Yb against the textbook closed form of the two-link planar arm (Spong, Hutchinson and Vidyasagar, ch. 7)") {
  // tau_0 = ZZR0 qdd0 + ZZR1 (qdd0 + qdd1) + MXR1 L0 ((2 qdd0 + qdd1) c1 - (2 qd0 qd1 + qd1^2) s1)
  //         + g0 (MXR0 cos q0 + MXR1 cos(q0 + q1)),
  // tau_1 = ZZR1 (qdd0 + qdd1) + MXR1 (L0 (qdd0 c1 + qd0^2 s1) + g0 cos(q0 + q1)).
  std::mt19937 rng(5);
  const Modeld model = variant(random_model(2, rng), Friction::none, true);
  RegressorData<double> rd(model);
  const VecX q = uniform(2, -3, 3, rng), qd = uniform(2, -2, 2, rng), qdd = uniform(2, -5, 5, rng);
  const double L0 = model.L()(0), g = model.g0(), c1 = std::cos(q(1)), s1 = std::sin(q(1));
  MatX expected(2, 4);  // columns ZZR0, ZZR1, MXR0, MXR1
  expected << qdd(0), qdd(0) + qdd(1), g * std::cos(q(0)),
      L0 * ((2 * qdd(0) + qdd(1)) * c1 - (2 * qd(0) * qd(1) + qd(1) * qd(1)) * s1) + g * std::cos(q(0) + q(1)),
      0, qdd(0) + qdd(1), 0, L0 * (qdd(0) * c1 + qd(0) * qd(0) * s1) + g * std::cos(q(0) + q(1));
  CHECK(close(MatX(nrplanar::base_regressor(model, rd, q, qd, qdd)), expected, 1e-14, "Yb 2-R closed form"));
}

template <int K>
void check_fixed(std::mt19937& rng) {
  const Modeld model = random_model(K, rng);
  const auto fmodel = fixed<K>(model);
  RegressorData<double> rd(model);
  auto frd = std::make_unique<RegressorData<double, K>>(fmodel);
  const VecX q = uniform(K, -3, 3, rng), qd = uniform(K, -2, 2, rng), qdd = uniform(K, -5, 5, rng);
  const Eigen::Matrix<double, K, 1> fq = q, fqd = qd, fqdd = qdd;
  INFO("N = " << K);
  CHECK(MatX(nrplanar::regressor(fmodel, *frd, fq, fqd, fqdd)) == nrplanar::regressor(model, rd, q, qd, qdd));
  CHECK(MatX(nrplanar::base_regressor(fmodel, *frd, fq, fqd, fqdd)) == nrplanar::base_regressor(model, rd, q, qd, qdd));
  CHECK(VecX(nrplanar::base_parameters(fmodel, *frd)) == nrplanar::base_parameters(model, rd));
  CHECK(VecX(nrplanar::standard_parameters(fmodel, *frd)) == nrplanar::standard_parameters(model, rd));
  Data<double, K> fdata(fmodel);
  const VecX tau = nrplanar::rnea(fmodel, fdata, fq, fqd, fqdd);
  CHECK(close(VecX(frd->Yb * frd->theta_b), tau, 1e-12, "fixed N: Yb theta_b vs rnea"));
  CHECK(close(VecX(frd->Y * frd->theta), tau, 1e-12, "fixed N: Y theta vs rnea"));
}

TEST_CASE("fixed N gives the same numbers as dynamic N (full friction: the largest layout)") {
  std::mt19937 rng(6);
  check_fixed<1>(rng);
  check_fixed<2>(rng);
  check_fixed<3>(rng);
  check_fixed<5>(rng);
  check_fixed<10>(rng);
}

TEST_CASE("AutoDiff through the regressors: d(Yb theta_b)/dq, /dqd equal the analytic rnea_derivatives") {
  std::mt19937 rng(7);
  for (int n : {1, 3, 8}) {
    const Modeld model = random_model(n, rng);
    Data<double> data(model);
    const VecX q = uniform(n, -3, 3, rng), qd = uniform(n, -2, 2, rng), qdd = uniform(n, -5, 5, rng);
    nrplanar::rnea_derivatives(model, data, q, qd, qdd);
    const auto amodel = model.cast<AD1>();
    RegressorData<AD1> ard(amodel);
    const auto theta_b = nrplanar::base_parameters(amodel, ard);
    const auto theta = nrplanar::standard_parameters(amodel, ard);
    for (int j = 0; j < n; ++j) {
      const VecX e = VecX::Unit(n, j);
      INFO("n = " << n << ", j = " << j);
      const Eigen::Matrix<AD1, Eigen::Dynamic, 1> dq = nrplanar::base_regressor(amodel, ard, along(q, e), constant(qd),
                                                                                 constant(qdd)) * theta_b;
      CHECK(close(derivatives(dq), MatX(data.dtau_dq.col(j)), 1e-11, "AutoDiff d(Yb theta_b)/dq vs rnea_derivatives"));
      const Eigen::Matrix<AD1, Eigen::Dynamic, 1> dqd =
          nrplanar::regressor(amodel, ard, constant(q), along(qd, e), constant(qdd)) * theta;
      CHECK(close(derivatives(dqd), MatX(data.dtau_dqd.col(j)), 1e-11, "AutoDiff d(Y theta)/dqd vs rnea_derivatives"));
    }
  }
}

TEST_CASE("the regressors on float and on AutoDiffScalar<VectorXd> (derivatives with respect to the lengths)") {
  std::mt19937 rng(8);
  const int n = 4;
  const Modeld model = random_model(n, rng);
  RegressorData<double> rd(model);
  const VecX q = uniform(n, -3, 3, rng), qd = uniform(n, -2, 2, rng), qdd = uniform(n, -5, 5, rng);
  const MatX Yb = nrplanar::base_regressor(model, rd, q, qd, qdd);

  const auto fmodel = model.cast<float>();
  RegressorData<float> frd(fmodel);
  const MatX fYb = nrplanar::base_regressor(fmodel, frd, q.cast<float>(), qd.cast<float>(), qdd.cast<float>())
                       .cast<double>();
  CHECK(close(fYb, Yb, 1e-4, "Yb float vs double"));

  // d Yb / d L_1 and d Yb / d L_2 by AutoDiff against central differences of the double regressor; every
  // parameter carries derivatives of one size (see harness::coherent_cast)
  using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;
  const auto lift = [](double v) { return AD(v, VecX::Zero(2)); };
  Eigen::Matrix<AD, Eigen::Dynamic, 1> L = model.L().unaryExpr(lift);
  L(1).derivatives()(0) = 1;
  L(2).derivatives()(1) = 1;
  const nrplanar::Model<AD> amodel(L, model.Lc().unaryExpr(lift), model.m().unaryExpr(lift), model.I().unaryExpr(lift),
                                   model.B().unaryExpr(lift), lift(model.m_load()), lift(model.g0()));
  RegressorData<AD> ard(amodel);
  const auto& aYb = nrplanar::base_regressor(amodel, ard, q.unaryExpr(lift), qd.unaryExpr(lift), qdd.unaryExpr(lift));
  for (int d = 0; d < 2; ++d) {
    MatX dYb(n, rd.pb);
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < rd.pb; ++c) dYb(i, c) = aYb(i, c).derivatives()(d);  // every entry carries two derivatives
    const double h = 1e-6;
    VecX Lp = model.L(), Lm = model.L();
    Lp(1 + d) += h;
    Lm(1 + d) -= h;
    const Modeld mp(Lp, model.Lc(), model.m(), model.I(), model.B(), model.m_load(), model.g0());
    const Modeld mm(Lm, model.Lc(), model.m(), model.I(), model.B(), model.m_load(), model.g0());
    RegressorData<double> rp(mp), rm(mm);
    const MatX fd =
        (MatX(nrplanar::base_regressor(mp, rp, q, qd, qdd)) - MatX(nrplanar::base_regressor(mm, rm, q, qd, qdd))) / (2 * h);
    CHECK(close(dYb, fd, 1e-8, "AutoDiff dYb/dL vs central difference"));
  }
}

TEST_CASE("names follow the layout") {
  const Modeld model = Modeld::uniform(2, 1.0, 1.0, 0.0, 0.0, 0.0);  // no gravity
  CHECK(RegressorData<double>(model).base_names() == std::vector<std::string>{"ZZR[0]", "ZZR[1]", "MXR[1]"});
  const RegressorData<double> full(model, Friction::full);
  CHECK(full.standard_names() ==
        std::vector<std::string>{"ZZ[0]", "ZZ[1]", "MX[0]", "MX[1]", "M[0]", "M[1]", "m_load", "B[0,0]", "B[1,1]", "B[0,1]"});
  CHECK(full.base_names() == std::vector<std::string>{"ZZR[0]", "ZZR[1]", "MXR[1]", "B[0,0]", "B[1,1]", "B[0,1]"});
  CHECK(int(full.base_names().size()) == full.pb);
  CHECK(int(full.standard_names().size()) == full.p);
}

TEST_CASE("bad input gets a clear error") {
  const Modeld model = Modeld::uniform(3);
  RegressorData<double> rd(model);
  const VecX ok = VecX::Zero(3), bad = VecX::Zero(4);
  CHECK_THROWS_WITH(nrplanar::regressor(model, rd, bad, ok, ok), "q: expected size 3, got 4");
  CHECK_THROWS_WITH(nrplanar::base_regressor(model, rd, ok, ok, bad), "qdd: expected size 3, got 4");
  const Modeld other = Modeld::uniform(4);
  CHECK_THROWS_WITH(nrplanar::base_regressor(other, rd, bad, bad, bad), Catch::Contains("rdata: was built for a model with 3 joints"));
  const Modeld flat = Modeld::uniform(3, 1.0, 1.0, 0.0, 0.0, 0.0);
  CHECK_THROWS_WITH(nrplanar::base_parameters(flat, rd), Catch::Contains("g0 != 0, this one has g0 = 0"));
  std::mt19937 rng(9);
  const Modeld rough = random_model(3, rng);  // full B
  RegressorData<double> diagonal(rough, Friction::diagonal), none(rough, Friction::none);
  CHECK_THROWS_AS(nrplanar::base_parameters(rough, diagonal), nrplanar::ParameterError);
  CHECK_THROWS_WITH(nrplanar::standard_parameters(rough, diagonal), Catch::Contains("B: has off-diagonal entries"));
  CHECK_THROWS_WITH(nrplanar::base_parameters(rough, none), Catch::Contains("B: is not zero"));
}

TEST_CASE("the regressors are O(n^2): exactly 4 n^2 + 21 n + 2 (base) and 8 n^2 + 25 n + 3 (standard) flops") {
  using C = nrplanar::OpCounter;
  for (int n : {1, 5, 10, 40}) {
    const auto model = Modeld::uniform(n, 0.9, 1.3, 0.2, 0.4).cast<C>();  // diagonal friction
    RegressorData<C> rd(model);
    const Eigen::Matrix<C, Eigen::Dynamic, 1> q = VecX::LinSpaced(n, -1, 1).cast<C>();
    nrplanar::OpCounts::reset();
    nrplanar::base_regressor(model, rd, q, q, q);
    const nrplanar::OpCounts base = nrplanar::OpCounts::snapshot();
    nrplanar::OpCounts::reset();
    nrplanar::regressor(model, rd, q, q, q);
    const nrplanar::OpCounts standard = nrplanar::OpCounts::snapshot();
    INFO("n = " << n);
    CHECK(base.flops() == std::uint64_t(4 * n * n + 21 * n + 2));
    CHECK(standard.flops() == std::uint64_t(8 * n * n + 25 * n + 3));
    CHECK(base.sin == std::uint64_t(n));
    CHECK(base.cos == std::uint64_t(n));
  }
}
