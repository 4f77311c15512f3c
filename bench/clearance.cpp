// Clearance queries per second (issue 12): a 20-link arm against 10 obstacles of mixed shapes (4 circles, 3 walls,
// 3 convex polygons), the whole query (kinematics, every link against every obstacle, the gradient) with fixed and
// dynamic N, the geometric part alone, and the kinematics alone for scale.
//
//   clearance [--dump=FILE] [Google Benchmark flags]
//
// --dump=FILE writes the scene, 256 configurations and the C++ results (distance, pair, gradient) as JSON, at full
// precision, and exits: bench/clearance_numpy.py checks its numpy version against them before timing both.
#include <nrplanar/world/clearance.hpp>

#include <cstdio>
#include <fstream>
#include <memory>
#include <random>

#include "algorithms.hpp"

namespace {

constexpr int n_links = 20;
constexpr double link_radius = 0.05;

/// The scene: ten obstacles around the base, 2.5 to 6 m out, where the curled 20-link arm (9.5 m long) reaches them.
nrplanar::World<double> make_world() {
  nrplanar::World<double> w;
  const auto at = [](int k, double r) {
    const double a = 2 * 3.14159265358979323846 * k / 10;
    return Eigen::Vector2d(r * std::cos(a), r * std::sin(a));
  };
  const char* kinds = "cwpcwpcwcp";  // circles 0 3 6 8, walls 1 4 7, polygons 2 5 9 (3, 5 and 6 corners)
  for (int k = 0; k < 10; ++k) {
    const Eigen::Vector2d c = at(k, 2.5 + 0.35 * k);
    if (kinds[k] == 'c') {
      nrplanar::Circle<double> o;
      o.center = c;
      o.radius = 0.3 + 0.05 * k;
      w.add(o);
    } else if (kinds[k] == 'w') {
      nrplanar::Segment<double> s;
      s.a = c - Eigen::Vector2d(0.6, 0.4);
      s.b = c + Eigen::Vector2d(0.7, 0.5);
      w.add(s);
    } else {
      const int m = k == 2 ? 3 : k == 5 ? 5 : 6;
      nrplanar::Polygon<double> p;
      p.vertices.resize(2, m);
      for (int i = 0; i < m; ++i) p.vertices.col(i) = c + (0.6 + 0.1 * (i % 2)) * at(i * 10 / m, 1.0);
      w.add(p);
    }
  }
  return w;
}

/// 256 configurations in [-pi, pi]^n for the dump (the timing loops use bench::make_states).
Eigen::MatrixXd dump_configurations() {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-3.14159265358979323846, 3.14159265358979323846);
  Eigen::MatrixXd Q(n_links, 256);
  for (Eigen::Index k = 0; k < Q.size(); ++k) Q.data()[k] = u(rng);
  return Q;
}

int dump(const std::string& path) {
  const auto model = bench::make_model<double, Eigen::Dynamic>(bench::make_chain(n_links));
  const nrplanar::World<double> world = make_world();
  nrplanar::Data<double> data(model);
  nrplanar::Clearance<double> c(model);
  std::ofstream f(path);
  f.precision(17);
  const auto list = [&](auto&& values, long count) {
    f << "[";
    for (long i = 0; i < count; ++i) f << (i ? ", " : "") << values(i);
    f << "]";
  };
  f << "{\"L\": ";
  list([&](long i) { return model.L()(i); }, n_links);
  f << ", \"link_radius\": " << link_radius << ", \"obstacles\": [";
  for (int k = 0; k < world.size(); ++k) {
    f << (k ? ", " : "");
    if (world.shape(k) == nrplanar::Shape::circle) {
      const auto o = world.circle(k);
      f << "{\"kind\": \"circle\", \"center\": [" << o.center(0) << ", " << o.center(1) << "], \"radius\": " << o.radius << "}";
    } else if (world.shape(k) == nrplanar::Shape::segment) {
      const auto s = world.segment(k);
      f << "{\"kind\": \"segment\", \"a\": [" << s.a(0) << ", " << s.a(1) << "], \"b\": [" << s.b(0) << ", " << s.b(1) << "]}";
    } else {
      const Eigen::Matrix2Xd v = world.polygon(k).vertices;
      f << "{\"kind\": \"polygon\", \"vertices\": [";
      for (Eigen::Index i = 0; i < v.cols(); ++i) f << (i ? ", " : "") << "[" << v(0, i) << ", " << v(1, i) << "]";
      f << "]}";
    }
  }
  f << "], \"queries\": [";
  const Eigen::MatrixXd Q = dump_configurations();
  for (Eigen::Index j = 0; j < Q.cols(); ++j) {
    nrplanar::clearance(model, data, Q.col(j), world, link_radius, c);
    f << (j ? ",\n" : "\n") << "{\"q\": ";
    list([&](long i) { return Q(i, j); }, n_links);
    f << ", \"distance\": " << c.distance << ", \"link\": " << c.link << ", \"obstacle\": " << c.obstacle
      << ", \"gradient\": ";
    list([&](long i) { return c.gradient(i); }, n_links);
    f << "}";
  }
  f << "]}\n";
  std::fprintf(stderr, "wrote %s\n", path.c_str());
  return f ? 0 : 1;
}

template <int N>
struct Fixture {
  nrplanar::Model<double, N> model = bench::make_model<double, N>(bench::make_chain(n_links));
  nrplanar::Data<double, N> data{model};
  nrplanar::Clearance<double, N> out{model};
  nrplanar::World<double> world = make_world();
  Eigen::Matrix<double, N, Eigen::Dynamic> q{n_links, bench::States::K};
  Fixture() {
    const bench::States s = bench::make_states(n_links);
    for (int k = 0; k < bench::States::K; ++k)
      for (int i = 0; i < n_links; ++i) q(i, k) = 3.0 * s.q_at(k)[i];  // [-3, 3] rad: the arm curls among the obstacles
  }
};

template <int N>
NRPLANAR_BENCH_NOINLINE double query(Fixture<N>& f, int k) {
  return nrplanar::clearance(f.model, f.data, f.q.col(k), f.world, link_radius, f.out).distance;
}

template <int N>
void register_all(const char* label) {
  auto f = std::make_shared<Fixture<N>>();
  benchmark::RegisterBenchmark((std::string("clearance/") + label + "/20x10").c_str(), [f](benchmark::State& st) {
    int k = 0;
    for (auto _ : st) {
      benchmark::DoNotOptimize(query(*f, k));
      k = (k + 1) % bench::States::K;
    }
    st.SetItemsProcessed(st.iterations());
  });
  benchmark::RegisterBenchmark((std::string("clearance_at_joints/") + label + "/20x10").c_str(),
                               [f](benchmark::State& st) {
                                 nrplanar::fast_kinematics(f->model, f->data, f->q.col(0),
                                                           Eigen::Matrix<double, N, 1>::Zero(n_links));
                                 for (auto _ : st) {
                                   benchmark::DoNotOptimize(
                                       nrplanar::clearance(f->model, f->data, f->world, link_radius, f->out).distance);
                                 }
                                 st.SetItemsProcessed(st.iterations());
                               });
  benchmark::RegisterBenchmark((std::string("fast_kinematics/") + label + "/20").c_str(), [f](benchmark::State& st) {
    int k = 0;
    for (auto _ : st) {
      nrplanar::fast_kinematics(f->model, f->data, f->q.col(k), Eigen::Matrix<double, N, 1>::Zero(n_links));
      benchmark::DoNotOptimize(f->data.x);
      k = (k + 1) % bench::States::K;
    }
    st.SetItemsProcessed(st.iterations());
  });
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dump_path = bench::take_flag(&argc, argv, "dump");
  if (!dump_path.empty()) return dump(dump_path);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  register_all<n_links>("fixed");
  register_all<Eigen::Dynamic>("dynamic");
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
