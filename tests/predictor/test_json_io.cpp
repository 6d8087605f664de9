#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>

#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"

namespace trajfuse {
namespace {

std::string printf_17g(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

TEST(FormatDouble, EqualsPrintfSeventeenGForAnyFiniteDouble) {
  std::mt19937_64 rng(99);
  for (int i = 0; i < 200000; ++i) {
    const std::uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (!std::isfinite(v)) continue;
    ASSERT_EQ(format_double(v), printf_17g(v)) << bits;
  }
  for (double v : {0.0, -0.0, 1.0, -1.0, 0.1, 1e-300, 5e-324, 1e300, 123456789012345678.0, 0.5, 1.0 / 3.0,
                   std::numeric_limits<double>::max(), std::numeric_limits<double>::min(), 35.0, -8.0}) {
    EXPECT_EQ(format_double(v), printf_17g(v)) << v;
  }
}

TEST(FormatDouble, RoundTripsAndRejectsNonFinite) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1e6, 1e6);
  for (int i = 0; i < 10000; ++i) {
    const double v = u(rng);
    EXPECT_EQ(std::stod(format_double(v)), v);
  }
  EXPECT_THROW(format_double(std::nan("")), InputError);
  EXPECT_THROW(format_double(INFINITY), InputError);
}

TEST(DumpJson, WritesDoublesWithSeventeenDigitsAndKeepsIntegers) {
  nlohmann::ordered_json j;
  j["a"] = 0.1;
  j["b"] = 3;
  j["c"] = {1.5, -2.0};
  j["s"] = "x";
  EXPECT_EQ(dump_json(j), R"({"a":0.10000000000000001,"b":3,"c":[1.5,-2],"s":"x"})");
}

}  // namespace
}  // namespace trajfuse
