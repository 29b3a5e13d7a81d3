// Links ealio::ealio from an installed tree and uses its core: a preintegrated constant-rate
// rotation must match the closed form.
#include <cmath>
#include <cstdio>

#include "core/preintegration.h"
#include "core/so3.h"

int main() {
  ealio::ImuNoiseParams noise;
  ealio::Preintegration pre(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), noise);
  const Eigen::Vector3d w(0.0, 0.0, 0.5);
  for (int k = 0; k < 400; ++k) pre.IntegrateMeasurement(0.0025, Eigen::Vector3d::Zero(), w);
  const double err = ealio::so3::Log(pre.delta_q().toRotationMatrix()).z() - 0.5;
  std::printf("consumer: rotation error %.3g\n", err);
  return std::abs(err) < 1e-9 ? 0 : 1;
}
