// Profile checks, spline and resampling on synthetic geometry.
#include "railval/simulation/contact/profile.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "railval/acquisition/input_error.hpp"

namespace railval::simulation::contact {
namespace {

// Circle arc z = R - sqrt(R^2 - y^2) (concave up, centre above), curvature 1/R.
std::vector<ProfilePoint> arc(double radius, double half_width, double step) {
  std::vector<ProfilePoint> p;
  const int n = static_cast<int>(std::lround(2.0 * half_width / step));
  for (int k = 0; k <= n; ++k) {
    const double y = -half_width + k * step;
    p.push_back({y, radius - std::sqrt(radius * radius - y * y)});
  }
  return p;
}

std::string message_of(const std::vector<ProfilePoint>& p) {
  try {
    Profile(ProfileKind::kRail, p, "synthetic.dat");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ProfileSpline, InterpolatesItsKnotsExactly) {
  const Profile profile(ProfileKind::kRail, arc(0.3, 0.03, 1e-3), "arc");
  const ProfileSpline spline(profile);
  for (const auto& p : profile.points()) {
    // Only rounding: the knot value is returned by the a/b weights, ~1 ulp of 1e-3 m.
    EXPECT_NEAR(spline.z(p.y), p.z, 1e-15);
  }
}

TEST(ProfileSpline, CurvatureOfCircleArcMatchesClosedForm) {
  // R = 300 mm (a rail crown), h = 1 mm. The interpolating cubic's second
  // derivative error is <= ~h^2/12 * max|z''''| + end effects; z'''' ~ 3/R^3
  // near the top, so ~1e-5 1/m, i.e. ~3e-6 relative. The natural end
  // condition decays by ~0.27 per interval; 10 intervals in from each end it
  // is < 1e-5 of 1/R. Tolerance 1e-4 relative covers both with a margin.
  const double r = 0.3, h = 1e-3, w = 0.03;
  const ProfileSpline spline(Profile(ProfileKind::kRail, arc(r, w, h), "arc"));
  for (double y = -w + 10 * h; y <= w - 10 * h; y += 0.37 * h) {
    EXPECT_NEAR(spline.curvature(y), 1.0 / r, 1e-4 / r) << "y = " << y;
    const double z_exact = r - std::sqrt(r * r - y * y);
    // Value error of a cubic spline is O(h^4 z''''): ~1e-12 m; 1e-10 m leaves margin.
    EXPECT_NEAR(spline.z(y), z_exact, 1e-10);
    EXPECT_NEAR(spline.slope(y), y / std::sqrt(r * r - y * y), 1e-7);
  }
}

TEST(ProfileSpline, RefusesQueriesOutsideTheProfile) {
  const ProfileSpline spline(Profile(ProfileKind::kRail, arc(0.3, 0.03, 1e-3), "arc"));
  EXPECT_THROW(spline.z(0.031), std::domain_error);
  EXPECT_THROW(spline.curvature(-0.031), std::domain_error);
}

TEST(ProfileResample, KeepsGeometryAndEndsOnAUniformGrid) {
  const Profile original(ProfileKind::kWheel, arc(0.3, 0.03, 1e-3), "arc");
  const Profile fine = resample(original, 0.25e-3);
  EXPECT_EQ(fine.kind(), ProfileKind::kWheel);
  EXPECT_DOUBLE_EQ(fine.y_min(), original.y_min());
  EXPECT_DOUBLE_EQ(fine.y_max(), original.y_max());
  EXPECT_EQ(fine.points().size(), 241u);
  for (const auto& p : fine.points()) {
    // Interior: the O(h^4) value error above. Within 10 knots of an end the
    // natural condition z'' = 0 (true z'' = 1/R) costs up to ~h^2/(6R) ~ 0.6 um.
    const bool interior = std::abs(p.y) <= 0.02;
    EXPECT_NEAR(p.z, 0.3 - std::sqrt(0.09 - p.y * p.y), interior ? 1e-10 : 1e-6) << p.y;
  }
}

TEST(ProfileCheck, StoresPointsWithYIncreasing) {
  auto p = arc(0.3, 0.03, 1e-3);
  std::reverse(p.begin(), p.end());
  const Profile profile(ProfileKind::kRail, p, "reversed");
  EXPECT_LT(profile.points().front().y, profile.points().back().y);
}

TEST(ProfileCheck, RefusesTooFewPoints) {
  EXPECT_NE(message_of(arc(0.3, 0.002, 1e-3)).find("at least 10 profile points, got 5"),
            std::string::npos);
}

TEST(ProfileCheck, RefusesNonFinite) {
  auto p = arc(0.3, 0.03, 1e-3);
  p[7].z = std::nan("");
  EXPECT_NE(message_of(p).find("expected finite"), std::string::npos);
}

TEST(ProfileCheck, RefusesDuplicatePoint) {
  auto p = arc(0.3, 0.03, 1e-3);
  p.insert(p.begin() + 5, p[5]);
  EXPECT_NE(message_of(p).find("duplicate point"), std::string::npos);
}

TEST(ProfileCheck, RefusesGapOverFiveMillimetres) {
  auto p = arc(0.3, 0.03, 1e-3);
  p.erase(p.begin() + 10, p.begin() + 16);  // 6 mm gap
  EXPECT_NE(message_of(p).find("gap of"), std::string::npos);
}

TEST(ProfileCheck, RefusesLoop) {
  // A zig-zag whose fourth segment crosses the first.
  std::vector<ProfilePoint> p;
  for (int k = 0; k < 10; ++k) p.push_back({k * 1e-3, 0.0});
  p[1] = {2e-3, 0.0};
  p[2] = {2e-3, 1e-3};
  p[3] = {1e-3, -1e-3};  // segment 2-3 crosses segment 0-1 at y = 1.5 mm
  EXPECT_NE(message_of(p).find("cross itself"), std::string::npos) << message_of(p);
}

TEST(ProfileCheck, RefusesNonMonotoneY) {
  // Back-tracking in y without crossing: a hook.
  std::vector<ProfilePoint> p;
  for (int k = 0; k < 10; ++k) p.push_back({k * 1e-3, 0.0});
  p[5] = {3.5e-3, 2e-3};
  EXPECT_NE(message_of(p).find("strictly increasing"), std::string::npos) << message_of(p);
}

}  // namespace
}  // namespace railval::simulation::contact
