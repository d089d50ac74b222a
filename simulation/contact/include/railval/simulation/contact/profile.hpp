#pragma once
// Wheel and rail cross-section profiles and a smooth interpolant over them.
//
// Profile frame (one frame for wheels and rails, SI units, metres):
//   y  lateral, positive toward the FIELD side (away from the track centre),
//      negative toward the track centre. A wheel's flange therefore lies at
//      negative y; a rail's gauge face lies at negative y.
//   z  vertical, positive UP (a wheel's flange tip has the lowest z).
//   origin as given by the file (S1002 and the UIC 519 wheels: the tread
//      reference point, z = 0 there; UIC60: the rail top; SUIC519A: as
//      drawn, top at y = +14.3 mm, z = +0.49 mm).
// Its axes point as railval's track frame (y left, z up) for the LEFT wheel
// and rail; the right side is the mirror image (y_track = -y_profile + offset).
// Contact geometry does that mapping per side.
// Points are stored with y strictly increasing (track-centre side first).

#include <cstdint>
#include <string>
#include <vector>

namespace railval::simulation::contact {

enum class ProfileKind { kWheel, kRail };

struct ProfilePoint {
  double y = 0.0;  // m, profile frame
  double z = 0.0;  // m, profile frame, up
};

// Limits the constructor checks. Defaults suit measured and standard
// profiles: 1 nm is far below any measurement resolution (the shipped UIC60
// has 19 nm steps on its gauge face), 5 mm is the largest gap over which a
// cubic still follows a wheel flange root.
struct ProfileCheckLimits {
  std::size_t min_points = 10;
  double min_spacing_m = 1e-9;  // closer consecutive points count as duplicates
  double max_spacing_m = 5e-3;  // larger chord between neighbours is a gap
};

class Profile {
 public:
  // Checks the points (count, finite, spacing, no loop, y monotone) and
  // throws railval::InputError naming `source` and, when `lines` is given
  // (one 1-based line per point), the offending line. Points may run with y
  // increasing or decreasing; they are stored increasing.
  Profile(ProfileKind kind, std::vector<ProfilePoint> points, std::string source,
          std::vector<std::int64_t> lines = {}, const ProfileCheckLimits& limits = {});

  ProfileKind kind() const { return kind_; }
  const std::vector<ProfilePoint>& points() const { return points_; }
  const std::string& source() const { return source_; }
  double y_min() const { return points_.front().y; }
  double y_max() const { return points_.back().y; }

 private:
  ProfileKind kind_;
  std::vector<ProfilePoint> points_;
  std::string source_;
};

// Natural interpolating cubic spline z(y) through a profile's points: C2, so
// curvature is continuous. Second-derivative error is O(h^2) in the point
// spacing h away from the ends (the natural end condition z'' = 0 perturbs
// the first few intervals). Ill-conditioned where the profile is near
// vertical (|dz/dy| >> 1, e.g. the lower gauge face of a rail).
class ProfileSpline {
 public:
  explicit ProfileSpline(const Profile& profile);

  // Queries throw std::domain_error outside [y_min, y_max]. y in m.
  double z(double y) const;          // m
  double slope(double y) const;      // dz/dy, dimensionless
  double curvature(double y) const;  // 1/m, z''/(1+z'^2)^1.5, > 0 when concave up
  double y_min() const { return y_.front(); }
  double y_max() const { return y_.back(); }

 private:
  std::size_t interval(double y) const;

  std::vector<double> y_;
  std::vector<double> z_;
  std::vector<double> m_;  // z'' at the knots, 1/m
};

// Samples the spline of `profile` at a uniform y step (m) from y_min to
// y_max (the last point is y_max even when the step does not divide the
// range). The result keeps kind and source.
Profile resample(const Profile& profile, double step_m);

}  // namespace railval::simulation::contact
