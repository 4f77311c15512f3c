// The paper's model of a 5-R arm: x, J, Jd (kinmodel) and H, h, g (dynmodel) at one state, printed.
#include <iostream>
#include <nrplanar/nrplanar.hpp>

int main() {
  // Five slender links of 0.4 m and 1 kg, a 0.5 kg load, viscous friction 0.05 N m s/rad at every joint.
  const auto arm = nrplanar::Model<double, 5>::uniform(5, 0.4, 1.0, 0.05, 0.5);
  nrplanar::Data<double, 5> data(arm);
  Eigen::Matrix<double, 5, 1> q, qd;
  q << 0.3, 0.4, -0.2, 0.5, 0.1;
  qd << 0.5, -0.3, 0.2, 0.1, -0.4;

  nrplanar::dynmodel(arm, data, q, qd);  // fills x, J, Jd as kinmodel does, then H, h, g
  const Eigen::IOFormat fmt(6, 0, "  ", "\n", "    ", "");
  std::cout << "5-R arm, q = " << q.transpose() << " rad, qd = " << qd.transpose() << " rad/s\n"
            << "x [m]:\n" << data.x.transpose().format(fmt) << "\nJ [m/rad]:\n" << data.J.format(fmt)
            << "\nJd [m/(rad s)]:\n" << data.Jd.format(fmt) << "\nH [kg m^2]:\n" << data.H.format(fmt)
            << "\nh [N m]:\n" << data.h.transpose().format(fmt) << "\ng [N m]:\n" << data.g.transpose().format(fmt)
            << "\ntau to hold qdd = 0 [N m]:\n" << (data.h + arm.B() * qd + data.g).transpose().format(fmt) << "\n";
}
