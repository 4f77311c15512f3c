// Built against the installed package: a 2-R arm stretched along x has its tip at (L1 + L2, 0).
#include <cmath>
#include <cstdio>
#include <nrplanar/nrplanar.hpp>

int main() {
  const auto model = nrplanar::Model<double, 2>::uniform(2, 0.5);
  nrplanar::Data<double, 2> data(model);
  nrplanar::kinmodel(model, data, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
  const bool ok = std::abs(data.x(0) - 1.0) < 1e-15 && std::abs(data.x(1)) < 1e-15;
  std::printf("consumer: tip (%g, %g) %s\n", data.x(0), data.x(1), ok ? "ok" : "WRONG");
  return ok ? 0 : 1;
}
