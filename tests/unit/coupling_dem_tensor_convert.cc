// The one place of sign conversion (coupling/point/tensor_convert.h) and the small
// tensor helpers of the DEM point. References: identities (round trips exact,
// sign flips exact), the isotropic stiffness of macro (K, G recovered to 1e-12),
// rotation matrices orthonormal to 1e-14.
#include <coupling/point/dem_material_point.h>
#include <coupling/point/tensor_convert.h>
#include <gtest/gtest.h>
#include <macro/materials/mohr_coulomb.h>
#include <random>

using namespace coupling;

namespace
{
macro::Stress3 random_symmetric(std::mt19937_64 &rng)
{
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  macro::Stress3 s;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = i; j < 3; ++j)
      s[i][j] = 1e5 * u(rng);
  return s;
}
} // namespace

TEST(TensorConvert, RoundTripsAreExactAndFlipTheSign)
{
  std::mt19937_64 rng(3);
  for (int k = 0; k < 20; ++k)
  {
    const macro::Stress3 s = random_symmetric(rng);
    const micro::Mat3 m    = to_micro_stress(s);
    EXPECT_TRUE(to_macro_stress(m) == s);
    EXPECT_TRUE(to_macro_strain(to_micro_strain(s)) == s);
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
      {
        EXPECT_EQ(m(i, j), -s[i][j]);
        EXPECT_EQ(to_micro_strain(s)(i, j), -s[i][j]);
      }
  }
}

TEST(TensorConvert, CompressionPositiveIsotropicStressIsNegativeInMacro)
{
  // 100 kPa of compression in micro is -100 kPa (tension positive) in macro.
  const macro::Stress3 s = to_macro_stress(100e3 * micro::Mat3::Identity());
  EXPECT_DOUBLE_EQ(dealii::trace(s) / 3.0, -100e3);
  // A contraction of 1e-3 (micro, compression positive) is -1e-3 in macro.
  const macro::Strain3 e = to_macro_strain(1e-3 * micro::Mat3::Identity());
  EXPECT_DOUBLE_EQ(e[1][1], -1e-3);
}

TEST(TensorConvert, NonSymmetricMicroStressIsSymmetrised)
{
  micro::Mat3 m = micro::Mat3::Zero();
  m(0, 1)       = 2.0;
  m(1, 0)       = 4.0;
  EXPECT_DOUBLE_EQ(to_macro_stress(m)[0][1], -3.0);
}

TEST(TensorConvert, VelocityGradientImposesTheIncrement)
{
  std::mt19937_64 rng(5);
  const macro::Strain3 d = random_symmetric(rng) * 1e-8;
  const micro::Mat3 L    = velocity_gradient(d, 0.25);
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      EXPECT_NEAR(L(i, j) * 0.25, d[i][j], 1e-20);
  EXPECT_NEAR((L - L.transpose()).norm(), 0.0, 0.0);
}

TEST(TensorConvert, TangentMinorSymmetrisationAndIsotropicPart)
{
  // An isotropic stiffness written with only one of each minor pair filled
  // is recovered exactly by to_macro_tangent; isotropic_part returns it too.
  const double E = 30e6, nu = 0.25;
  const macro::Tangent3 iso = macro::isotropic_stiffness(E, nu);
  Stiffness81 c{};
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      for (unsigned int k = 0; k < 3; ++k)
        for (unsigned int l = 0; l < 3; ++l)
          c[i][j][k][l] = iso[i][j][k][l];
  // break the minor symmetry while keeping the symmetric part
  c[0][1][2][2] += 5e5;
  c[1][0][2][2] -= 5e5;
  const macro::Tangent3 t = to_macro_tangent(c);
  const macro::Tangent3 p = isotropic_part(t);
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      for (unsigned int k = 0; k < 3; ++k)
        for (unsigned int l = 0; l < 3; ++l)
        {
          EXPECT_NEAR(t[i][j][k][l], iso[i][j][k][l], 1e-9 * E);
          EXPECT_NEAR(p[i][j][k][l], iso[i][j][k][l], 1e-12 * E);
        }
  EXPECT_NEAR(major_asymmetry(iso), 0.0, 1e-15);
}

TEST(TensorConvert, RotationsAreProperAndDeterministic)
{
  for (auto mode : {RotationMode::random, RotationMode::vertical})
    for (std::uint64_t seed = 1; seed < 6; ++seed)
    {
      const micro::Mat3 R = random_rotation(seed, mode, 1);
      EXPECT_NEAR((R * R.transpose() - micro::Mat3::Identity()).norm(), 0.0, 1e-14);
      EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
      EXPECT_EQ((R - random_rotation(seed, mode, 1)).norm(), 0.0);
      if (mode == RotationMode::vertical)
      {
        EXPECT_NEAR((R * micro::Vec3::UnitY() - micro::Vec3::UnitY()).norm(), 0.0, 1e-15);
      }
    }
  EXPECT_EQ((random_rotation(1, RotationMode::none, 2) - micro::Mat3::Identity()).norm(),
            0.0);
  EXPECT_THROW(random_rotation(1, RotationMode::vertical, 3), std::invalid_argument);
}

TEST(TensorConvert, RotatedPackingKeepsDistances)
{
  micro::Packing p;
  p.h                    = 2.0 * micro::Mat3::Identity();
  p.position             = {micro::Vec3(0.1, 0.2, 0.3), micro::Vec3(1.5, 0.4, 1.9)};
  p.radius               = {0.1, 0.2};
  const micro::Mat3 R    = random_rotation(9, RotationMode::random, 1);
  const micro::Packing q = rotate_packing(p, R);
  EXPECT_NEAR((q.position[1] - q.position[0]).norm(),
              (p.position[1] - p.position[0]).norm(),
              1e-15);
  EXPECT_NEAR(q.h.determinant(), p.h.determinant(), 1e-14);
}
