#include <gtest/gtest.h>

#include "idem/levelset/grid.hpp"

using namespace idem;

TEST(LevelSetGrid, TrilinearInterpolationIsExactForLinearFields) {
  // φ = a·x + b: trilinear interpolation reproduces linear functions exactly (to float storage).
  const Eigen::Vector3d a(0.3, -0.7, 0.2);
  const double b = -0.1, h = 0.5;
  const Eigen::Vector3d o(-1, -2, 0.5);
  std::array<int, 3> dims{5, 6, 7};
  std::vector<float> v;
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i) v.push_back(static_cast<float>(a.dot(o + h * Eigen::Vector3d(i, j, k)) + b));
  levelset::Grid g(o, h, dims, v);
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.1, -0.3, 1.7), Eigen::Vector3d(-0.99, 0.49, 3.4)}) {
    Eigen::Vector3d grad;
    const double val = g.value_and_gradient(p, grad);
    EXPECT_NEAR(val, a.dot(p) + b, 1e-6);
    EXPECT_NEAR((grad - a).norm(), 0.0, 1e-6);
  }
  // Outside: positive offset by the distance to the box, no gradient.
  Eigen::Vector3d grad;
  const Eigen::Vector3d out = g.upper() + Eigen::Vector3d(1, 0, 0);
  EXPECT_NEAR(g.value_and_gradient(out, grad), a.dot(g.upper()) + b + 1.0, 1e-6);
  EXPECT_EQ(grad.norm(), 0.0);
}
