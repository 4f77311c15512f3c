// A linear Data (Storage::linear: no n x n matrices) serves the O(n) algorithms with the results of the paper's
// Lagrangian route, and the algorithms that fill an n x n matrix refuse it with an error naming `data`.
#include <catch2/catch.hpp>
#include <nrplanar/nrplanar.hpp>

#include "harness.hpp"

using namespace harness;
using nrplanar::Data;
using nrplanar::Modeld;
using nrplanar::Storage;

TEST_CASE("a linear Data holds no n x n matrix and gives the O(n) algorithms' results, n = 1..100") {
  std::mt19937 rng(11);
  for (int n : sizes) {
    INFO("n = " << n);
    const Modeld model = random_model(n, rng);
    Data<double> lin(model, Storage::linear), ref(model);
    CHECK_FALSE(lin.full());
    CHECK(ref.full());
    for (const MatX* m : {&lin.H, &lin.Hchol, &lin.C, &lin.dtau_dq, &lin.dtau_dqd, &lin.dqdd_dq, &lin.dqdd_dqd,
                          &lin.Minv})
      CHECK(m->size() == 0);
    CHECK(lin.Wsolve.size() == 0);
    const VecX q = uniform(n, -3.2, 3.2, rng), qd = uniform(n, -2, 2, rng), qdd = uniform(n, -5, 5, rng);
    nrplanar::dynmodel(model, ref, q, qd);  // the Lagrangian route, eqs. (1)-(15), on a full Data
    const VecX tau = ref.H * qdd + ref.h + model.B() * qd + ref.g;
    CHECK(close(nrplanar::rnea(model, lin, q, qd, qdd), tau, 1e-11, "rnea"));
    CHECK(close(nrplanar::nonlinear_effects(model, lin, q, qd), VecX(ref.h + model.B() * qd + ref.g), 1e-11, "nle"));
    const VecX qdd_back = ref.H.llt().solve(tau - ref.h - model.B() * qd - ref.g);
    CHECK(close(nrplanar::aba(model, lin, q, qd, tau), qdd_back, 1e-9, "aba"));
    nrplanar::fast_kinematics(model, lin, q, qd);
    CHECK(close(lin.x, ref.x, 1e-12, "x"));
    CHECK(close(lin.J, ref.J, 1e-12, "J"));
    CHECK(close(lin.Jd, ref.Jd, 1e-12, "Jd"));
    CHECK(nrplanar::kinetic_energy(model, lin, q, qd) == Approx(0.5 * qd.dot(ref.H * qd)).epsilon(1e-12));
  }
}

TEST_CASE("the algorithms that fill an n x n matrix refuse a linear Data, naming it and themselves") {
  const Modeld model = Modeld::uniform(4, 0.5, 1.0, 0.1, 0.2);
  Data<double> lin(model, Storage::linear);
  const VecX q = VecX::LinSpaced(4, 0.1, 0.4), qd = -q;
  // The message of what `call` throws: a ParameterError for the field `data`.
  const auto refusal = [](const auto& call) -> std::string {
    try {
      call();
    } catch (const nrplanar::ParameterError& e) {
      return e.field() == "data" ? e.what() : "another field: " + e.field();
    }
    return "nothing thrown";
  };
  for (const auto& [algorithm, message] : std::vector<std::pair<std::string, std::string>>{
           {"crba", refusal([&] { nrplanar::crba(model, lin, q); })},
           {"forward_dynamics", refusal([&] { nrplanar::forward_dynamics(model, lin, q, qd, q); })},
           {"dynmodel", refusal([&] { nrplanar::dynmodel(model, lin, q, qd); })},
           {"coriolis_matrix", refusal([&] { nrplanar::coriolis_matrix(model, lin, q, qd); })},
           {"rnea_derivatives", refusal([&] { nrplanar::rnea_derivatives(model, lin, q, qd, q); })},
           {"aba_derivatives", refusal([&] { nrplanar::aba_derivatives(model, lin, q, qd, q); })}}) {
    INFO(algorithm << ": " << message);
    CHECK(message.find("Storage::linear") != std::string::npos);
    CHECK(message.find("without the n x n matrices that " + algorithm + " fills") != std::string::npos);
  }
}

TEST_CASE("with a fixed N every member is inline: a linear Data is full") {
  const Modeld dyn = Modeld::uniform(3, 0.5, 1.0, 0.1, 0.2);
  const auto model = fixed<3>(dyn);
  Data<double, 3> data(model, Storage::linear);
  CHECK(data.full());
  const Eigen::Vector3d q(0.1, -0.4, 0.7);
  Data<double> ref(dyn);
  CHECK(close(nrplanar::crba(model, data, q), nrplanar::crba(dyn, ref, VecX(q)), 1e-15, "crba"));
}
