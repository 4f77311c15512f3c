// A tiny driver for instruction counts: calls one nrplanar algorithm K times at size n (dynamic N), so that
// `valgrind --tool=callgrind` run with two values of K gives instructions per call = difference / difference in K,
// free of the set-up. Used by bench/run.py.
//
//   callgrind_driver <rnea|aba|crba|nle|kinmodel|dynmodel> <n> <K>
#include <cstdlib>
#include <iostream>
#include <string>

#include "algorithms.hpp"

namespace {
template <typename Algo>
double drive(int n, long K) {
  using Model = nrplanar::Model<double, Eigen::Dynamic>;
  const Model model = bench::make_model<double, Eigen::Dynamic>(bench::make_chain(n));
  nrplanar::Data<double, Eigen::Dynamic> data(model);
  const bench::States s = bench::make_states(n);
  const Eigen::Map<const Eigen::MatrixXd> q(s.q.data(), n, bench::States::K), qd(s.qd.data(), n, bench::States::K),
      qdd(s.qdd.data(), n, bench::States::K), tau(s.tau.data(), n, bench::States::K);
  double sum = 0;
  for (long i = 0; i < K; ++i) {
    const int k = static_cast<int>(i % bench::States::K);
    bench::call<Algo>(model, data, q.col(k), qd.col(k), qdd.col(k), tau.col(k));
    sum += data.x(0);
  }
  return sum;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: callgrind_driver <algorithm> <n> <K>\n";
    return 1;
  }
  const std::string algo = argv[1];
  const int n = std::atoi(argv[2]);
  const long K = std::atol(argv[3]);
  bool found = false;
  double sum = 0;
  bench::for_each_algorithm([&](auto* tag) {
    using Algo = std::remove_pointer_t<decltype(tag)>;
    const std::string name = Algo::name;
    if (name == algo || (algo == "nle" && name == "nonlinear_effects")) {
      sum = drive<Algo>(n, K);
      found = true;
    }
  });
  if (!found) {
    std::cerr << "callgrind_driver: no algorithm '" << algo << "' in this build\n";
    return 1;
  }
  std::cout << algo << " n=" << n << " K=" << K << " checksum " << sum << "\n";
  return 0;
}
