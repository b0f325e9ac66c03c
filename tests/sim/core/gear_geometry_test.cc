#include "sim/core/gear_geometry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

#include "sim/core/units.h"

namespace gearsim {
namespace {

InvoluteWheel Wheel(int teeth, double module_mm, double pressure_deg = 20.0, double shift = 0.0,
                    double thinning_mm = 0.0) {
  InvoluteWheel w;
  w.teeth = teeth;
  w.module_m = MmToM(module_mm);
  w.pressure_angle_rad = DegToRad(pressure_deg);
  w.profile_shift = shift;
  w.thinning_m = MmToM(thinning_mm);
  return w;
}

// The flank on the positive-angle side of ToothOutline, from the form circle to the tip.
std::vector<std::array<double, 2>> UpperFlank(const InvoluteWheel& w, int samples) {
  const auto outline = ToothOutline(w, samples);
  std::vector<std::array<double, 2>> flank;
  for (const auto& p : outline) {
    if (std::atan2(p[1], p[0]) > 0.0 && std::hypot(p[0], p[1]) >= w.base_radius_m() * 0.999999 &&
        std::hypot(p[0], p[1]) < w.tip_radius_m() * (1 - 1e-12)) {
      flank.push_back(p);
    }
  }
  std::sort(flank.begin(), flank.end(), [](const auto& a, const auto& b) {
    return std::hypot(a[0], a[1]) < std::hypot(b[0], b[1]);
  });
  return flank;
}

const InvoluteWheel kWheels[] = {Wheel(40, 0.5), Wheel(17, 1.0, 25.0, 0.3), Wheel(60, 2.0, 14.5),
                                 Wheel(23, 0.8, 20.0, -0.2, 0.05)};

// The defining property of an involute: its normal is tangent to the base circle. The normal of
// each chord of a finely sampled flank must pass the centre at r_b = r cos(alpha).
TEST(GearGeometryTest, FlankNormalsAreTangentToTheBaseCircle) {
  for (const InvoluteWheel& w : kWheels) {
    const double r_b = 0.5 * w.module_m * w.teeth * std::cos(w.pressure_angle_rad);
    const auto flank = UpperFlank(w, 2000);
    ASSERT_GT(flank.size(), 1000u);
    double worst = 0.0;
    for (std::size_t i = 0; i + 1 < flank.size(); ++i) {
      const double dx = flank[i + 1][0] - flank[i][0], dy = flank[i + 1][1] - flank[i][1];
      // The normal through the chord's midpoint is at distance |m x t| / |t| from the origin,
      // t the chord direction (the normal's own direction is perpendicular to t).
      const double mx = 0.5 * (flank[i][0] + flank[i + 1][0]);
      const double my = 0.5 * (flank[i][1] + flank[i + 1][1]);
      const double distance = std::abs(mx * dx + my * dy) / std::hypot(dx, dy);
      worst = std::max(worst, std::abs(distance - r_b) / r_b);
    }
    EXPECT_LT(worst, 1e-5) << w.teeth << " teeth";
  }
}

// At the reference circle the flank meets the radius at the pressure angle alpha, and the tooth is
// m (pi/2 + 2 x tan(alpha)) - thinning thick along that circle (ISO 21771).
TEST(GearGeometryTest, ReferenceCircleHasThePressureAngleAndTheNominalThickness) {
  for (const InvoluteWheel& w : kWheels) {
    const double r = 0.5 * w.module_m * w.teeth;
    const auto flank = UpperFlank(w, 4000);
    std::size_t i = 1;
    while (std::hypot(flank[i + 1][0], flank[i + 1][1]) < r) ++i;
    // The flank's angle to the radius: tan(beta) = R d(theta)/dR, from chords i-1..i and
    // i..i+1 at their midpoints, interpolated to R = r (second order in the chord length).
    auto beta_at_chord = [&](std::size_t k) {
      const auto& a = flank[k];
      const auto& b = flank[k + 1];
      const double ra = std::hypot(a[0], a[1]), rb = std::hypot(b[0], b[1]);
      const double dtheta = std::atan2(b[1], b[0]) - std::atan2(a[1], a[0]);
      return std::array<double, 2>{0.5 * (ra + rb),
                                   std::atan(0.5 * (ra + rb) * dtheta / (rb - ra))};
    };
    auto [r0, beta0] = beta_at_chord(i - 1);
    auto [r1, beta1] = beta_at_chord(i);
    if (r1 < r) {
      std::tie(r0, beta0) = std::pair(r1, beta1);
      std::tie(r1, beta1) = std::pair(beta_at_chord(i + 1)[0], beta_at_chord(i + 1)[1]);
    }
    const double beta = beta0 + (beta1 - beta0) * (r - r0) / (r1 - r0);
    EXPECT_NEAR(std::abs(beta), w.pressure_angle_rad, 1e-8) << w.teeth << " teeth";
    // The thickness: the crossing of R = r on the chord, within its bow ds^2 / (8 rho) ~ 1e-11 m.
    const auto& a = flank[i];
    const auto& b = flank[i + 1];
    const double ra = std::hypot(a[0], a[1]), rb = std::hypot(b[0], b[1]);
    const double f = (r - ra) / (rb - ra);
    const double x = a[0] + f * (b[0] - a[0]), y = a[1] + f * (b[1] - a[1]);
    const double expected =
        w.module_m * (0.5 * kPi + 2.0 * w.profile_shift * std::tan(w.pressure_angle_rad)) -
        w.thinning_m;
    EXPECT_NEAR(2.0 * r * std::atan2(y, x), expected, 5e-11) << w.teeth << " teeth";
  }
}

// The exact tooth's support point in every direction is as far along it as the finely drawn
// tooth reaches, and never short of any drawn point: the drawing lies inside the exact region
// (chords of a convex curve), within FlankChordError of it.
TEST(GearGeometryTest, ToothSupportIsTheOutlinesFarthestPoint) {
  for (const InvoluteWheel& w : kWheels) {
    for (double inset : {0.0, 1e-6}) {
      const ToothProfile profile(w, inset);
      const auto outline = ToothOutline(w, 4000, inset);
      // The drawn tip land is three chords of the tip arc: r_a (1 - cos(psi_a / 3)) inside it.
      const double psi_tip = w.HalfThicknessAngle(w.tip_radius_m());
      const double slack =
          std::max(FlankChordError(w, 4000), w.tip_radius_m() * (1.0 - std::cos(psi_tip / 3.0))) +
          1e-15;
      for (int k = 0; k < 720; ++k) {
        const double a = 2.0 * kPi * k / 720 + 1e-3;
        const double dx = std::cos(a), dy = std::sin(a);
        const auto p = profile.Support(dx, dy);
        double drawn = -1e9;
        for (const auto& q : outline) drawn = std::max(drawn, q[0] * dx + q[1] * dy);
        EXPECT_GE(p[0] * dx + p[1] * dy, drawn - 1e-15) << w.teeth << " teeth, " << a;
        EXPECT_LE(p[0] * dx + p[1] * dy, drawn + slack) << w.teeth << " teeth, " << a;
      }
    }
  }
}

// The polygon of two wheel outlines, in mesh, as a 2-D solid: a point of one inside the other.
// Each outline is star-shaped about its centre, so "inside" is "nearer the centre than the
// outline along the same ray".
class PlanarPair {
 public:
  PlanarPair(const InvoluteWheel& a, const InvoluteWheel& b, double centre_distance, int samples)
      : a_(WheelOutline(a, samples)),
        b_(WheelOutline(b, samples)),
        angles_a_(Unwrapped(a_)),
        angles_b_(Unwrapped(b_)),
        distance_(centre_distance),
        reach_a_(a.tip_radius_m()),
        reach_b_(b.tip_radius_m()) {}

  // Whether B turned by phi about its centre (distance_, 0) overlaps A (unturned, at 0).
  bool Overlap(double phi) const {
    const double c = std::cos(phi), s = std::sin(phi);
    for (const auto& p : b_) {
      const double x = distance_ + c * p[0] - s * p[1], y = s * p[0] + c * p[1];
      if (std::hypot(x, y) < reach_a_ && Inside(a_, angles_a_, x, y)) return true;
    }
    for (const auto& p : a_) {
      const double x = p[0] - distance_, y = p[1];
      if (std::hypot(x, y) >= reach_b_) continue;
      if (Inside(b_, angles_b_, c * x + s * y, -s * x + c * y)) return true;
    }
    return false;
  }

 private:
  // The outline's vertices turn counter-clockwise once: find the edge the ray crosses by
  // bisection on their angles, then compare distances along the ray.
  static bool Inside(const std::vector<std::array<double, 2>>& outline,
                     const std::vector<double>& angles, double x, double y) {
    double angle = std::atan2(y, x);
    while (angle < angles.front()) angle += 2 * kPi;
    while (angle >= angles.front() + 2 * kPi) angle -= 2 * kPi;
    const std::size_t n = outline.size();
    const std::size_t i =
        std::upper_bound(angles.begin(), angles.end(), angle) - angles.begin() - 1;
    const auto& p = outline[i];
    const auto& q = outline[(i + 1) % n];
    const double dx = q[0] - p[0], dy = q[1] - p[1];
    const double ux = std::cos(angle), uy = std::sin(angle);
    const double t = (p[0] * dy - p[1] * dx) / (ux * dy - uy * dx);
    return std::hypot(x, y) < t;
  }

  static std::vector<double> Unwrapped(const std::vector<std::array<double, 2>>& outline) {
    std::vector<double> angles;
    for (const auto& p : outline) {
      double a = std::atan2(p[1], p[0]);
      while (!angles.empty() && a < angles.back() - kPi) a += 2 * kPi;  // not round-off
      angles.push_back(a);
    }
    return angles;
  }

  std::vector<std::array<double, 2>> a_, b_;
  std::vector<double> angles_a_, angles_b_;
  double distance_, reach_a_, reach_b_;
};

// Bisects the driven wheel's angle from the centred phase to the first overlap, both ways.
std::array<double, 2> PolygonStops(const InvoluteWheel& a, const InvoluteWheel& b,
                                   double centre_distance, int samples) {
  const PlanarPair pair(a, b, centre_distance, samples);
  // A's tooth 0 points at B along +x; B shows it the middle of a space: teeth at pi +- pitch/2.
  const double centred = kPi - kPi / b.teeth;
  EXPECT_FALSE(pair.Overlap(centred));
  std::array<double, 2> stop{};
  for (int side = 0; side < 2; ++side) {
    const double direction = side == 0 ? -1.0 : 1.0;
    double free = 0.0, hit = 0.5 * b.angular_pitch_rad();
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (free + hit);
      (pair.Overlap(centred + direction * mid) ? hit : free) = mid;
    }
    stop[side] = direction * free;
  }
  return stop;
}

// The involute backlash formula (MeshOf) against the play of the two drawn outlines found by
// turning one against the other: different thinnings, centre distance errors, profile shifts,
// tooth counts and pressure angles. The outlines lie inside the teeth by FlankChordError at most,
// so the polygon's play may exceed the formula's by 2 (e_a + e_b) / r_b,driven, never fall short.
TEST(GearGeometryTest, OutlinesTurnedAgainstEachOtherHaveTheComputedPlay) {
  struct Case {
    InvoluteWheel a, b;
    double error_mm;
  };
  const Case cases[] = {
      {Wheel(40, 0.5, 20, 0, 0.17), Wheel(40, 0.5), 0.0},
      {Wheel(40, 0.5), Wheel(40, 0.5), 0.05},
      {Wheel(30, 0.5, 20, 0, 0.02), Wheel(52, 0.5, 20, 0, 0.03), -0.02},
      {Wheel(17, 1.0, 25, 0.3, 0.05), Wheel(40, 1.0, 25, -0.1), 0.04},
      {Wheel(60, 2.0, 14.5), Wheel(25, 2.0, 14.5, 0.2, 0.1), 0.0},
  };
  constexpr int kSamples = 256;
  for (const Case& c : cases) {
    const MeshGeometry g = MeshOf(c.a, c.b, MmToM(c.error_mm), "mesh");
    const auto stop = PolygonStops(c.a, c.b, g.centre_distance_m, kSamples);
    const double polygon_play = stop[1] - stop[0];
    const double slack = 2.0 * (FlankChordError(c.a, kSamples) + FlankChordError(c.b, kSamples)) /
                         c.b.base_radius_m();
    EXPECT_GE(polygon_play, g.play_at_driven_rad - 1e-10) << c.a.teeth << ":" << c.b.teeth;
    EXPECT_LE(polygon_play, g.play_at_driven_rad + slack + 1e-10) << c.a.teeth << ":" << c.b.teeth;
    EXPECT_NEAR(stop[1], -stop[0], 1e-9) << "the centred phase is the middle of the play";
  }
}

// For a small change of the centre distance the backlash grows by 2 da tan(alpha_w) (the
// standard relation); thinning adds its own thickness times r_w / r.
TEST(GearGeometryTest, SmallChangesFollowTheStandardRelations) {
  const InvoluteWheel a = Wheel(30, 0.5, 20, 0.1), b = Wheel(45, 0.5, 20, -0.05);
  const MeshGeometry base = MeshOf(a, b, 0.0, "mesh");
  EXPECT_NEAR(base.circumferential_backlash_m, 0.0, 1e-15);
  const double da = 1e-7;
  const MeshGeometry moved = MeshOf(a, b, da, "mesh");
  EXPECT_NEAR(
      moved.circumferential_backlash_m / (2.0 * da * std::tan(base.operating_pressure_angle_rad)),
      1.0, 1e-3);
  InvoluteWheel thin = a;
  thin.thinning_m = 1e-5;
  const MeshGeometry thinned = MeshOf(thin, b, 0.0, "mesh");
  EXPECT_NEAR(thinned.circumferential_backlash_m,
              1e-5 * base.operating_radius_m[0] / a.reference_radius_m(), 1e-15);
  EXPECT_NEAR(thinned.normal_backlash_m,
              thinned.circumferential_backlash_m * std::cos(base.operating_pressure_angle_rad),
              1e-18);
}

TEST(GearGeometryTest, ThinningForPlayGivesThatPlay) {
  const InvoluteWheel a = Wheel(40, 0.5), b = Wheel(40, 0.5);
  for (double error_mm : {0.0, 0.01}) {
    for (bool driver : {true, false}) {
      InvoluteWheel ta = a, tb = b;
      (driver ? ta : tb).thinning_m = ThinningForPlay(a, b, MmToM(error_mm), DegToRad(1.0), driver);
      EXPECT_NEAR(MeshOf(ta, tb, MmToM(error_mm), "m").play_at_driven_rad, DegToRad(1.0), 1e-13);
    }
  }
}

TEST(GearGeometryTest, ImpossibleMeshesAreRefusedWithTheReason) {
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const InvoluteWheel a = Wheel(40, 0.5), b = Wheel(40, 0.5);
  EXPECT_NE(message([&] {
              MeshOf(a, b, -1e-5, "meshes.motor_load");
            }).find("meshes.motor_load.centre_distance_error_m: the teeth would jam"),
            std::string::npos);
  EXPECT_NE(message([&] { MeshOf(a, b, 0.4e-3, "m"); }).find("contact ratio would be"),
            std::string::npos);
  EXPECT_NE(message([&] { MeshOf(Wheel(8, 1.0), Wheel(8, 1.0), 0.0, "m"); }).find("interference"),
            std::string::npos);
  EXPECT_NE(message([&] { MeshOf(a, Wheel(40, 0.6), 0.0, "m"); }).find("same module"),
            std::string::npos);
  EXPECT_NE(message([&] {
              Wheel(10, 1.0, 20, 0.9).Validate("gears.load");
            }).find("gears.load.thinning_m: the teeth would come to a point"),
            std::string::npos);
}

}  // namespace
}  // namespace gearsim
