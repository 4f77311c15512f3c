// The cost of contact in a simulation's right-hand side (issue 13): the free right-hand side, aba(q, qd, tau), beside
// the one with contact, Contact::compute(q, qd, z) then aba(q, qd, tau + tau_c), in one run, for
//   wipe4/...  a 4-R arm whose tip ball presses a wall (the wiping example), fixed and dynamic N;
//   links7/... a 7-R arm whose seven capsules meet a disk, a wall and a box (21 pairs), some of them in contact.
// First each case checks that the two differ by the contact alone, H (qdd_contact - qdd_free) = tau_c, and that
// something touches.
#include <nrplanar/aba.hpp>
#include <nrplanar/crba.hpp>
#include <nrplanar/world/contact.hpp>

#include <cstdio>
#include <memory>

#include "algorithms.hpp"

namespace {

template <int N>
struct Case {
  nrplanar::Model<double, N> model;
  nrplanar::Data<double, N> data;
  nrplanar::Contact<double, N> contact;
  Eigen::Matrix<double, N, 1> q, qd, tau;
  Eigen::VectorXd z;
  Case(const nrplanar::Model<double, N>& m, const nrplanar::World<double>& w, const nrplanar::ContactParams<double>& p,
       const Eigen::Matrix<double, N, 1>& q0)
      : model(m), data(m), contact(m, w, p), q(q0), qd(Eigen::Matrix<double, N, 1>::LinSpaced(m.n(), 0.1, -0.2)),
        tau(Eigen::Matrix<double, N, 1>::Constant(m.n(), 1.0)), z(Eigen::VectorXd::Constant(contact.size(), 1e-4)) {}
};

template <int N>
NRPLANAR_BENCH_NOINLINE double free_rhs(Case<N>& c) {
  return nrplanar::aba(c.model, c.data, c.q, c.qd, c.tau)(0);
}

template <int N>
NRPLANAR_BENCH_NOINLINE double contact_rhs(Case<N>& c) {
  c.contact.compute(c.q, c.qd, c.z);
  return nrplanar::aba(c.model, c.data, c.q, c.qd, c.tau + c.contact.tau())(0) + c.contact.zd()(0);
}

template <int N>
void register_case(const std::string& name, std::shared_ptr<Case<N>> c) {
  // the two right-hand sides differ by the contact alone: H (qdd_contact - qdd_free) = tau_c
  free_rhs(*c);
  const Eigen::Matrix<double, N, 1> qdd_free = c->data.qdd;
  contact_rhs(*c);
  const Eigen::Matrix<double, N, 1> dqdd = c->data.qdd - qdd_free;
  int touching = 0;
  for (int i = 0; i < c->contact.size(); ++i) touching += c->contact.pair(i).mode != nrplanar::ContactMode::separated;
  const double err = (nrplanar::crba(c->model, c->data, c->q) * dqdd - c->contact.tau()).norm();
  if (err > 1e-9 * c->contact.tau().norm() || touching == 0) {
    std::fprintf(stderr, "%s: the right-hand sides disagree or nothing touches\n", name.c_str());
    std::exit(1);
  }
  std::fprintf(stderr, "%s: %d pairs, %d in contact, |H dqdd - tau_c| = %.1e\n", name.c_str(), c->contact.size(),
               touching, err);
  benchmark::RegisterBenchmark((name + "/free_rhs").c_str(), [c](benchmark::State& st) {
    for (auto _ : st) benchmark::DoNotOptimize(free_rhs(*c));
  });
  benchmark::RegisterBenchmark((name + "/contact_rhs").c_str(), [c](benchmark::State& st) {
    for (auto _ : st) benchmark::DoNotOptimize(contact_rhs(*c));
  });
}

/// A wall just under the tip of q0, so that the tip ball presses it by 1 mm.
template <int N>
nrplanar::World<double> wall_under_tip(const nrplanar::Model<double, N>& model, const Eigen::Matrix<double, N, 1>& q0,
                                       double r) {
  nrplanar::Data<double, N> d(model);
  nrplanar::fast_kinematics(model, d, q0, Eigen::Matrix<double, N, 1>::Zero(model.n()));
  nrplanar::World<double> w;
  nrplanar::Segment<double> s;
  s.a << d.x(0) - 0.5, d.x(1) - r + 1e-3;
  s.b << d.x(0) + 0.5, d.x(1) - r + 1e-3;
  w.add(s);
  return w;
}

template <int N>
void register_wipe(const char* label) {
  const auto model = bench::make_model<double, N>(bench::make_chain(4));
  const Eigen::Matrix<double, N, 1> q0 = Eigen::Matrix<double, N, 1>::LinSpaced(4, -0.4, 0.5);
  const nrplanar::ContactParams<double> p;
  register_case<N>(std::string("wipe4/") + label, std::make_shared<Case<N>>(model, wall_under_tip(model, q0, p.radius), p, q0));
}

template <int N>
void register_links(const char* label) {
  const auto model = bench::make_model<double, N>(bench::make_chain(7));
  const Eigen::Matrix<double, N, 1> q0 = Eigen::Matrix<double, N, 1>::LinSpaced(7, -0.6, 0.6);
  nrplanar::Data<double, N> d(model);
  nrplanar::fast_kinematics(model, d, q0, Eigen::Matrix<double, N, 1>::Zero(7));
  nrplanar::World<double> w;  // each obstacle placed on one joint, so that some capsules touch
  nrplanar::Circle<double> disk;
  disk.center = d.joints.col(2) + Eigen::Vector2d(0, 0.05);
  disk.radius = 0.06;
  w.add(disk);
  nrplanar::Segment<double> wall;
  wall.a = d.joints.col(4) + Eigen::Vector2d(-0.3, 0.03);
  wall.b = d.joints.col(4) + Eigen::Vector2d(0.3, 0.05);
  w.add(wall);
  nrplanar::Polygon<double> box;
  box.vertices.resize(2, 4);
  box.vertices << 0, 0.2, 0.2, 0, -0.15, -0.15, 0.05, 0.05;
  box.vertices.colwise() += d.joints.col(6);
  w.add(box);
  nrplanar::ContactParams<double> p;
  p.links = true;
  p.radius = 0.05;
  register_case<N>(std::string("links7/") + label, std::make_shared<Case<N>>(model, w, p, q0));
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  register_wipe<4>("fixed");
  register_wipe<Eigen::Dynamic>("dynamic");
  register_links<7>("fixed");
  register_links<Eigen::Dynamic>("dynamic");
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
