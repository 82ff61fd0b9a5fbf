#include "coupling/point/tensor_convert.h"

#include <cmath>

namespace coupling
{
macro::Stress3 to_macro_stress(const micro::Mat3 &s)
{
  macro::Stress3 out;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = i; j < 3; ++j)
      out[i][j] = -0.5 * (s(i, j) + s(j, i));
  return out;
}

micro::Mat3 to_micro_stress(const macro::Stress3 &s)
{
  micro::Mat3 out;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      out(i, j) = -s[i][j];
  return out;
}

micro::Mat3 to_micro_strain(const macro::Strain3 &e)
{
  micro::Mat3 out;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      out(i, j) = -e[i][j];
  return out;
}

macro::Strain3 to_macro_strain(const micro::Mat3 &e)
{
  macro::Strain3 out;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = i; j < 3; ++j)
      out[i][j] = -0.5 * (e(i, j) + e(j, i));
  return out;
}

micro::Mat3 velocity_gradient(const macro::Strain3 &d_eps, const double duration)
{
  micro::Mat3 L;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      L(i, j) = d_eps[i][j] / duration;
  return L;
}

macro::Tangent3 to_macro_tangent(const Stiffness81 &c)
{
  macro::Tangent3 out;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = i; j < 3; ++j)
      for (unsigned int k = 0; k < 3; ++k)
        for (unsigned int l = k; l < 3; ++l)
          out[i][j][k][l] =
              0.25 * (c[i][j][k][l] + c[j][i][k][l] + c[i][j][l][k] + c[j][i][l][k]);
  return out;
}

double frobenius(const macro::Strain3 &t)
{
  return std::sqrt(dealii::scalar_product(t, t));
}

double major_asymmetry(const macro::Tangent3 &c)
{
  double diff = 0.0, norm = 0.0;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      for (unsigned int k = 0; k < 3; ++k)
        for (unsigned int l = 0; l < 3; ++l)
        {
          const double a = c[i][j][k][l], b = c[k][l][i][j];
          diff += (a - b) * (a - b);
          norm += a * a;
        }
  return norm > 0.0 ? std::sqrt(diff / norm) : 0.0;
}

} // namespace coupling
