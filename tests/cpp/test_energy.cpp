// Energies and centre of mass against dynmodel (H, g, com), AutoDiff gradients, the power balance along a motion
// of the full model, every Scalar and N (float and double, N = 1, 2, 3, 5, 10, 30, Dynamic).
#include <catch2/catch.hpp>
#include <nrplanar/aba.hpp>
#include <nrplanar/dynmodel.hpp>
#include <nrplanar/energy.hpp>

#include "harness.hpp"

using namespace harness;
using nrplanar::Data;
using nrplanar::Modeld;

TEST_CASE("kinetic energy is 1/2 qd' H qd, potential energy has gradient g, n = 1..100") {
  std::mt19937 rng(71);
  for (int n : sizes) {
    const Modeld model = random_model(n, rng);
    Data<double> data(model), ref(model);
    const VecX q = uniform(n, -3.2, 3.2, rng), qd = uniform(n, -2, 2, rng);
    nrplanar::dynmodel(model, ref, q, qd);
    INFO("n = " << n);
    const double T = nrplanar::kinetic_energy(model, data, q, qd);
    CHECK(T == Approx(0.5 * qd.dot(ref.H * qd)).epsilon(1e-12));
    const double V = nrplanar::potential_energy(model, data, q);
    double Vref = model.m_load() * ref.x(1);
    for (int i = 0; i < n; ++i) Vref += model.m()(i) * ref.com(1, i);
    CHECK(V == Approx(model.g0() * Vref).epsilon(1e-12).margin(1e-12));
    CHECK(nrplanar::energy(model, data, q, qd) == Approx(T + V).epsilon(1e-15));
    CHECK(data.kinetic_energy == T);
    CHECK(data.potential_energy == V);

    const auto amodel = model.cast<AD1>();
    Data<AD1> adata(amodel);
    VecX grad(n);
    for (int j = 0; j < n; ++j)
      grad(j) = nrplanar::potential_energy(amodel, adata, along(q, VecX::Unit(n, j))).derivatives()(0);
    CHECK(close(grad, VecX(ref.g), 1e-11, "dV/dq (AutoDiff) vs dynmodel g", 1e-12));
  }
}

TEST_CASE("power balance: dE/dt = qd' (tau - B qd) along the motion of the full model") {
  std::mt19937 rng(72);
  for (int n : {1, 2, 5, 30, 100}) {
    const Modeld model = random_model(n, rng);
    Data<double> data(model);
    const VecX q = uniform(n, -3.2, 3.2, rng), qd = uniform(n, -2, 2, rng), tau = uniform(n, -5, 5, rng);
    const VecX qdd = nrplanar::aba(model, data, q, qd, tau);
    const auto amodel = model.cast<AD1>();
    Data<AD1> adata(amodel);
    const double Edot = nrplanar::energy(amodel, adata, along(q, qd), along(qd, qdd)).derivatives()(0);
    const double power = qd.dot(tau - model.B() * qd);
    INFO("n = " << n);
    CHECK(close(Eigen::Matrix<double, 1, 1>(Edot), Eigen::Matrix<double, 1, 1>(power), 1e-10, "dE/dt vs power",
                qd.cwiseAbs().dot(tau.cwiseAbs())));
  }
}

TEST_CASE("center_of_mass and jacobian_com against dynmodel's centres of mass and AutoDiff; g = g0 M Jcom(y)") {
  std::mt19937 rng(73);
  for (int n : sizes) {
    const Modeld model = random_model(n, rng);
    Data<double> data(model), ref(model);
    const VecX q = uniform(n, -3.2, 3.2, rng);
    nrplanar::dynmodel(model, ref, q, VecX::Zero(n));
    const double M = model.m().sum() + model.m_load();
    const Eigen::Vector2d c = (ref.com * model.m() + model.m_load() * ref.x) / M;
    INFO("n = " << n);
    CHECK(close(nrplanar::center_of_mass(model, data, q), c, 1e-13, "com_total vs dynmodel", 1.0));
    const MatX Jc = nrplanar::jacobian_com(model, data, q);
    CHECK(close(data.com_total, c, 1e-13, "com_total from jacobian_com vs dynmodel", 1.0));
    CHECK(close(VecX(model.g0() * M * Jc.row(1).transpose()), VecX(ref.g), 1e-11, "g0 M Jcom(y) vs dynmodel g", 1e-12));
    const auto amodel = model.cast<AD1>();
    Data<AD1> adata(amodel);
    for (int j = 0; j < std::min(n, 10); ++j) {
      const auto& ac = nrplanar::center_of_mass(amodel, adata, along(q, VecX::Unit(n, j)));
      CHECK(close(derivatives(ac), MatX(Jc.col(j)), 1e-12, "Jcom vs AutoDiff of com_total", 1.0));
    }
  }
}

TEMPLATE_LIST_TEST_CASE("energy, center_of_mass and jacobian_com in every Scalar and N: within tol of the link-by-link "
                        "energies and dynmodel, fixed N is dynamic N bit for bit", "[cases]", Cases) {
  using S = typename TestType::Scalar;
  constexpr int N = TestType::N;
  using V = Eigen::Matrix<S, N, 1>;
  using One = Eigen::Matrix<double, 1, 1>;
  std::mt19937 rng(74);
  for (int n : case_sizes<N>({1, 3, 5, 10})) {
    const CaseArm<S, N> arm(n, rng);
    const Modeld& model = arm.model;
    const auto& smodel = arm.smodel;
    Data<S, N>& s = *arm.sdata;
    Data<double> data(model), ref(model);
    const VecX q = rounded<S>(uniform(n, -3, 3, rng)), qd = rounded<S>(uniform(n, -2, 2, rng));
    const V sq = q.cast<S>(), sqd = qd.cast<S>();
    const double T = harness::kinetic_energy<double>(model, q, qd), P = harness::potential_energy<double>(model, q);
    nrplanar::dynmodel(model, ref, q, VecX::Zero(n));
    const double M = model.m().sum() + model.m_load();
    const Eigen::Vector2d c = (ref.com * model.m() + model.m_load() * ref.x) / M;
    INFO("n = " << n);
    const double E = nrplanar::energy(smodel, s, sq, sqd);
    check_case<S, N>("energy vs link by link", One(E), One(nrplanar::energy(model, data, q, qd)), One(T + P), n,
                     std::abs(T) + std::abs(P));
    // the centre of mass is bit for bit the dynamic N's up to N = 5 only: from N = 10 on Eigen's fixed-size
    // reductions (the total mass, the mass-weighted sums) add in another order
    const bool bits = std::is_same_v<S, double> && N != Eigen::Dynamic && N <= 5;
    const Eigen::Vector2d com = nrplanar::center_of_mass(smodel, s, sq).template cast<double>();
    check_case(std::string("center_of_mass vs dynmodel ") + scalar_name<S>(), tol<S>(n), bits, com,
               nrplanar::center_of_mass(model, data, q), c, 1.0);
    const MatX Jc = nrplanar::jacobian_com(smodel, s, sq).template cast<double>();
    const MatX dynJc = nrplanar::jacobian_com(model, data, q);
    check_case(std::string("g0 M Jcom(y) vs dynmodel g ") + scalar_name<S>(), tol<S>(n), bits,
               VecX(model.g0() * M * Jc.row(1).transpose()), VecX(model.g0() * M * dynJc.row(1).transpose()),
               VecX(ref.g), std::abs(model.g0()) * M * (model.L().sum() + 1.0));
    check_bits(bits, Jc, dynJc);
  }
}

TEST_CASE("a massless arm has no centre of mass") {
  const Modeld empty(Eigen::Vector2d(1, 1), Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
  Data<double> edata(empty);
  CHECK_THROWS_AS(nrplanar::center_of_mass(empty, edata, Eigen::Vector2d::Zero()), std::invalid_argument);
  CHECK_THROWS_AS(nrplanar::jacobian_com(empty, edata, Eigen::Vector2d::Zero()), std::invalid_argument);
}
