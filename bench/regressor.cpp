// The regressor per call against rnea, and against the route without a regressor routine: the base columns from
// 3n rnea calls of prebuilt unit-parameter models (Y_ZZ,i from I_i = 1 alone; Y_MX,i = (tau(m_i = 1, Lc_i = 1) -
// tau(m_i = 1, Lc_i = -1)) / 2, since tau is c^2 Y_ZZ + c Y_MX + Y_M for m_i = 1, Lc_i = c), checked to agree first.
//
//   regressor [Google Benchmark flags, e.g. --benchmark_min_time=0.2 --benchmark_filter=/4$]
#include <nrplanar/regressor.hpp>
#include <nrplanar/rnea.hpp>

#include <memory>
#include <stdexcept>
#include <vector>

#include "algorithms.hpp"

namespace {

template <int N>
struct Fixture {
  using Vec = Eigen::Matrix<double, N, 1>;
  nrplanar::Model<double, N> model;
  nrplanar::Data<double, N> data;
  nrplanar::RegressorData<double, N> rd;
  std::vector<nrplanar::Model<double, N>> units;  // I_i = 1, then (m_i = 1, Lc_i = +1), (m_i = 1, Lc_i = -1)
  std::vector<nrplanar::Data<double, N>> unit_data;
  Eigen::MatrixXd Yc;  // the base regressor by rnea calls
  Vec q, qd, qdd;

  explicit Fixture(int n)
      : model(with_friction(bench::make_model<double, N>(bench::make_chain(n)))), data(model), rd(model),
        q(Vec::LinSpaced(n, -1.2, 0.9)), qd(Vec::LinSpaced(n, 0.7, -0.4)), qdd(Vec::LinSpaced(n, -1.5, 2.0)) {
    const Vec zero = Vec::Zero(n);
    for (int i = 0; i < n; ++i) {
      Vec I = zero, m = zero, lc = zero;
      I(i) = 1;
      units.emplace_back(model.L(), lc, m, I, Eigen::Matrix<double, N, N>::Zero(n, n), 0.0, model.g0());
      m(i) = 1;
      for (double c : {1.0, -1.0}) {
        lc(i) = c;
        units.emplace_back(model.L(), lc, m, zero, Eigen::Matrix<double, N, N>::Zero(n, n), 0.0, model.g0());
      }
    }
    for (const auto& u : units) unit_data.emplace_back(u);
    Yc = Eigen::MatrixXd::Zero(n, rd.pb);
    by_rnea();
    const Eigen::MatrixXd Yb = nrplanar::base_regressor(model, rd, q, qd, qdd);
    if ((Yb - Yc).cwiseAbs().maxCoeff() > 1e-12 * (1 + Yb.cwiseAbs().maxCoeff()))
      throw std::runtime_error("the two routes to the base regressor disagree");
    nrplanar::base_parameters(model, rd);
    const Eigen::VectorXd tau = nrplanar::rnea(model, data, q, qd, qdd);
    if ((Yb * rd.theta_b - tau).cwiseAbs().maxCoeff() > 1e-12 * (1 + tau.cwiseAbs().maxCoeff()))
      throw std::runtime_error("Yb theta_b differs from rnea");
  }

  static nrplanar::Model<double, N> with_friction(const nrplanar::Model<double, N>& m) {
    return nrplanar::Model<double, N>(m.L(), m.Lc(), m.m(), m.I(), 0.3 * Eigen::Matrix<double, N, N>::Identity(m.n(), m.n()),
                                      0.5, m.g0());
  }

  void by_rnea() {
    const int n = model.n();
    for (int i = 0; i < n; ++i) {
      Yc.col(rd.col_ZZR(i)) = nrplanar::rnea(units[3 * i], unit_data[3 * i], q, qd, qdd);
      if (i < rd.first_MXR()) continue;
      const Vec plus = nrplanar::rnea(units[3 * i + 1], unit_data[3 * i + 1], q, qd, qdd);
      Yc.col(rd.col_MXR(i)) = 0.5 * (plus - nrplanar::rnea(units[3 * i + 2], unit_data[3 * i + 2], q, qd, qdd));
    }
    for (int i = 0; i < n; ++i) Yc(i, 2 * n - rd.first_MXR() + i) = qd(i);
  }
};

template <int N>
void register_n(int n) {
  const std::string size = (N == Eigen::Dynamic ? "dynamic/" : "fixed/") + std::to_string(n);
  auto f = std::make_shared<Fixture<N>>(n);
  benchmark::RegisterBenchmark(("rnea/" + size).c_str(), [f](benchmark::State& s) {
    for (auto _ : s) benchmark::DoNotOptimize(nrplanar::rnea(f->model, f->data, f->q, f->qd, f->qdd).data());
  });
  benchmark::RegisterBenchmark(("base_regressor/" + size).c_str(), [f](benchmark::State& s) {
    for (auto _ : s) benchmark::DoNotOptimize(nrplanar::base_regressor(f->model, f->rd, f->q, f->qd, f->qdd).data());
  });
  benchmark::RegisterBenchmark(("regressor/" + size).c_str(), [f](benchmark::State& s) {
    for (auto _ : s) benchmark::DoNotOptimize(nrplanar::regressor(f->model, f->rd, f->q, f->qd, f->qdd).data());
  });
  benchmark::RegisterBenchmark(("base_regressor_by_3n_rnea/" + size).c_str(), [f](benchmark::State& s) {
    for (auto _ : s) {
      f->by_rnea();
      benchmark::DoNotOptimize(f->Yc.data());
    }
  });
}

}  // namespace

int main(int argc, char** argv) {
  register_n<4>(4);
  register_n<7>(7);
  for (int n : {2, 4, 7, 10, 20, 50}) register_n<Eigen::Dynamic>(n);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
