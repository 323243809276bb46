#include "pipeline/core/se2.h"

#include <gtest/gtest.h>

#include <random>

namespace rs {
namespace {

// Random poses from a fixed seed: property tests are deterministic.
class Se2Property : public ::testing::Test {
 protected:
  Se2 Random() {
    std::uniform_real_distribution<double> xy(-50.0, 50.0), th(-10.0, 10.0);
    return Se2(xy(rng_), xy(rng_), th(rng_));
  }
  std::mt19937 rng_{42};
};

void ExpectNear(const Se2& a, const Se2& b, double tol = 1e-9) {
  EXPECT_NEAR(a.x(), b.x(), tol);
  EXPECT_NEAR(a.y(), b.y(), tol);
  EXPECT_NEAR(NormalizeAngle(a.theta() - b.theta()), 0.0, tol);
}

TEST(NormalizeAngle, WrapsIntoHalfOpenInterval) {
  EXPECT_NEAR(NormalizeAngle(3.0 * kPi), -kPi, 1e-12);
  EXPECT_NEAR(NormalizeAngle(-kPi), -kPi, 1e-12);
  EXPECT_NEAR(NormalizeAngle(kPi / 2 + 4 * kPi), kPi / 2, 1e-12);
  EXPECT_NEAR(NormalizeAngle(-0.25), -0.25, 1e-15);
}

TEST(Se2, ComposesPointsLikeTheRotationMatrix) {
  const Se2 world_from_robot(1.0, 2.0, kPi / 2);
  const Eigen::Vector2d p_in_world = world_from_robot * Eigen::Vector2d(1.0, 0.0);
  EXPECT_NEAR(p_in_world.x(), 1.0, 1e-12);
  EXPECT_NEAR(p_in_world.y(), 3.0, 1e-12);
}

TEST_F(Se2Property, InverseIsTwoSided) {
  for (int i = 0; i < 200; ++i) {
    const Se2 t = Random();
    ExpectNear(t * t.Inverse(), Se2::Identity());
    ExpectNear(t.Inverse() * t, Se2::Identity());
  }
}

TEST_F(Se2Property, CompositionIsAssociative) {
  for (int i = 0; i < 200; ++i) {
    const Se2 a = Random(), b = Random(), c = Random();
    ExpectNear((a * b) * c, a * (b * c), 1e-8);
  }
}

TEST_F(Se2Property, ActionMatchesComposition) {
  for (int i = 0; i < 200; ++i) {
    const Se2 a = Random(), b = Random();
    const Eigen::Vector2d p(0.3 * i, -1.7);
    EXPECT_LT(((a * b) * p - a * (b * p)).norm(), 1e-9);
  }
}

TEST_F(Se2Property, ExpInvertsLog) {
  for (int i = 0; i < 200; ++i) {
    const Se2 t = Random();
    ExpectNear(Se2::Exp(t.Log()), t, 1e-8);
  }
  ExpectNear(Se2::Exp(Se2(1e-3, 2e-3, 1e-9).Log()), Se2(1e-3, 2e-3, 1e-9), 1e-12);
}

TEST_F(Se2Property, BetweenRecoversRelativePose) {
  for (int i = 0; i < 200; ++i) {
    const Se2 a = Random(), b = Random();
    ExpectNear(a * Between(a, b), b, 1e-8);
  }
}

TEST_F(Se2Property, InterpolationHitsEndpointsAndIsGeodesic) {
  for (int i = 0; i < 100; ++i) {
    const Se2 a = Random(), b = Random();
    ExpectNear(Interpolate(a, b, 0.0), a);
    ExpectNear(Interpolate(a, b, 1.0), b, 1e-8);
    // Halfway twice equals the whole relative motion.
    const Se2 half = Between(a, Interpolate(a, b, 0.5));
    ExpectNear(a * half * half, b, 1e-8);
  }
}

TEST_F(Se2Property, AdjointMovesTangentVectors) {
  // T * Exp(xi) * T^-1 == Exp(Ad(T) xi) for small xi.
  for (int i = 0; i < 100; ++i) {
    const Se2 t = Random();
    const Eigen::Vector3d xi(0.01, -0.02, 0.015);
    ExpectNear(t * Se2::Exp(xi) * t.Inverse(), Se2::Exp(Adjoint(t) * xi), 1e-9);
  }
}

}  // namespace
}  // namespace rs
