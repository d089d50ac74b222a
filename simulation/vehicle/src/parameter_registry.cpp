// The registries of parameter_registry.hpp: every number of a library file
// (docs/formats.md, "Vehicle library") with its unit, range and field, in
// the order the reader reads them.

#include "railval/simulation/vehicle/parameter_registry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace railval::simulation::vehicle {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMm = 1e-3;    // m per mm
constexpr double kMrad = 1e-3;  // rad per mrad

using Range = ParameterRange;

// Adds the entries of one table to a registry. `field` arguments are
// generic lambdas `[](auto& p) -> auto& { return p.member; }`, so one
// accessor serves the const get and the set.
template <class Target>
class TableEntries {
 public:
  using Entry = typename ParameterRegistry<Target>::Entry;

  TableEntries(ParameterRegistry<Target>& registry, std::string table, bool optional_table)
      : registry_(registry), prefix_(std::move(table) + "."), optional_table_(optional_table) {}

  // A scalar key stored as is.
  template <class Field>
  void number(std::string_view key, std::string_view unit, Range range, Field field,
              bool optional = false, std::string expected = {}) {
    add(
        key, unit, range, optional, std::move(expected),
        [field](const Target& p) { return field(p); },
        [field](Target& p, double v) { field(p) = v; });
  }

  // A scalar key with its own conversion to the field.
  void converted(std::string_view key, std::string_view unit, Range range,
                 std::function<double(const Target&)> get, std::function<void(Target&, double)> set,
                 bool optional = false, std::string expected = {}) {
    add(key, unit, range, optional, std::move(expected), std::move(get), std::move(set));
  }

  // A scalar key whose file unit is `scale` times the field's SI unit
  // (kN -> N: 1e3).
  void scaled(std::string_view key, std::string_view unit, Range range, double scale,
              double Target::*field, bool optional = false) {
    converted(
        key, unit, range, [field, scale](const Target& t) { return t.*field / scale; },
        [field, scale](Target& t, double v) { t.*field = v * scale; }, optional);
  }

  // An array key of three numbers into an Eigen::Vector3d field: entries
  // KEY[1] .. KEY[3] named by `components`.
  template <class Field>
  void vector3(std::string_view key, std::string_view unit, Range range,
               const std::array<const char*, 3>& components, Field field) {
    for (int i = 0; i < 3; ++i) {
      Entry e{info(fmt::format("{}[{}]", key, i + 1), unit, range, false, {}),
              [field, i](const Target& p) { return field(p)[i]; },
              [field, i](Target& p, double v) { field(p)[i] = v; }};
      e.info.component = components[static_cast<std::size_t>(i)];
      registry_.add(std::move(e));
    }
  }

  // The three keys of a rigid body's table; the wheelset's nominal radius is
  // also its c.g. height (and the template's nominal wheel radius).
  template <class Field>
  void body(Field field, bool wheelset) {
    number(
        "mass_kg", "kg", Range::positive(), [field](auto& p) -> auto& { return field(p).mass; });
    vector3(
        "inertia_kg_m2", "kg m^2", Range::positive(),
        wheelset ? std::array{"roll", "spin", "yaw"} : std::array{"roll", "pitch", "yaw"},
        [field](auto& p) -> auto& { return field(p).inertia; });
    if (wheelset) {
      converted(
          "nominal_radius_m", "m", Range::positive(),
          [field](const Target& p) { return field(p).cg_height; },
          [field](Target& p, double v) {
            field(p).cg_height = v;
            p.nominal_wheel_radius = v;
          });
    } else {
      number(
          "cg_height_m", "m",
          Range::positive(), [field](auto& p) -> auto& { return field(p).cg_height; });
    }
  }

 private:
  ParameterInfo info(std::string key, std::string_view unit, Range range, bool optional,
                     std::string expected) const {
    ParameterInfo i;
    i.path = prefix_ + key;
    i.unit = std::string(unit);
    i.range = range;
    i.optional = optional || optional_table_;
    i.expected = std::move(expected);
    return i;
  }

  void add(std::string_view key, std::string_view unit, Range range, bool optional,
           std::string expected, std::function<double(const Target&)> get,
           std::function<void(Target&, double)> set) {
    registry_.add(Entry{info(std::string(key), unit, range, optional, std::move(expected)),
                        std::move(get), std::move(set)});
  }

  ParameterRegistry<Target>& registry_;
  std::string prefix_;
  bool optional_table_;
};

constexpr std::array<const char*, 3> kXyz = {"x", "y", "z"};

ParameterRegistry<TwoAxleBogieParameters> make_two_axle_bogie_registry(bool three_axles) {
  using P = TwoAxleBogieParameters;
  ParameterRegistry<P> r(three_axles ? "three_axle_bogie" : "two_axle_bogie");
  TableEntries<P>(r, "carbody", false)
      .body(
          [](auto& p) -> auto& { return p.carbody; }, false);
  TableEntries<P>(r, "bogie_frame", false)
      .body(
          [](auto& p) -> auto& { return p.bogie_frame; }, false);
  TableEntries<P>(r, "wheelset", false)
      .body(
          [](auto& p) -> auto& { return p.wheelset; }, true);
  {
    TableEntries<P> g(r, "geometry", false);
    g.number(
        "bogie_half_distance_m", "m", Range::positive(),
        [](auto& p) -> auto& { return p.bogie_half_distance; });
    if (three_axles) {
      // Axles 1..3 from the bogie centre, + toward end 1.
      for (int i = 0; i < 3; ++i) {
        TableEntries<P>::Entry e;
        ParameterInfo& info = e.info;
        info.path = fmt::format("geometry.axle_offsets_m[{}]", i + 1);
        info.unit = "m";
        info.component = fmt::format("axle {}", i + 1);
        const auto at = static_cast<std::size_t>(i);
        e.get = [at](const P& p) { return at < p.axle_offsets.size() ? p.axle_offsets[at] : 0.0; };
        e.set = [at](P& p, double v) {
          p.axle_offsets.resize(3);
          p.axle_offsets[at] = v;
        };
        r.add(std::move(e));
      }
    } else {
      g.number(
          "wheelset_half_distance_m", "m", Range::positive(),
          [](auto& p) -> auto& { return p.wheelset_half_distance; });
    }
  }
  {
    TableEntries<P> s(r, "primary", false);
    s.vector3(
        "stiffness_N_per_m", "N/m", Range::non_negative(), kXyz,
        [](auto& p) -> auto& { return p.primary_stiffness; });
    s.vector3(
        "damping_N_s_per_m", "N s/m", Range::non_negative(), kXyz,
        [](auto& p) -> auto& { return p.primary_damping; });
    s.number(
        "half_span_m", "m", Range::positive(),
        [](auto& p) -> auto& { return p.primary_half_span; });
  }
  {
    TableEntries<P> s(r, "secondary", false);
    s.vector3(
        "stiffness_N_per_m", "N/m", Range::non_negative(), kXyz,
        [](auto& p) -> auto& { return p.secondary_stiffness; });
    s.vector3(
        "damping_N_s_per_m", "N s/m", Range::non_negative(), kXyz,
        [](auto& p) -> auto& { return p.secondary_damping; });
    s.number(
        "half_span_m", "m", Range::positive(),
        [](auto& p) -> auto& { return p.secondary_half_span; });
    s.number(
        "height_m", "m", Range::positive(), [](auto& p) -> auto& { return p.secondary_height; });
    // Left out: -1, at height_m.
    s.number(
        "lateral_height_m", "m", Range::positive(),
        [](auto& p) -> auto& { return p.secondary_lateral_height; }, true);
  }
  {
    TableEntries<P> y(r, "yaw_damper", true);
    y.number(
        "damping_N_s_per_m", "N s/m", Range::non_negative(),
        [](auto& p) -> auto& { return p.yaw_damper_damping; });
    y.number(
        "blow_off_velocity_m_per_s", "m/s", Range::positive(),
        [](auto& p) -> auto& { return p.yaw_damper_blow_off_velocity; });
    y.number(
        "damping_after_blow_off_N_s_per_m", "N s/m", Range::non_negative(),
        [](auto& p) -> auto& { return p.yaw_damper_damping_after; });
    y.number(
        "stiffness_N_per_m", "N/m", Range::non_negative(),
        [](auto& p) -> auto& { return p.yaw_damper_stiffness; });
    y.number(
        "half_span_m", "m", Range::positive(),
        [](auto& p) -> auto& { return p.yaw_damper_half_span; });
    y.number(
        "height_m", "m", Range::positive(), [](auto& p) -> auto& { return p.yaw_damper_height; });
  }
  {
    TableEntries<P> t(r, "traction_rod", true);
    t.vector3(
        "stiffness_N_per_m", "N/m", Range::non_negative(), kXyz,
        [](auto& p) -> auto& { return p.traction_rod_stiffness; });
    t.number(
        "height_m", "m", Range::positive(), [](auto& p) -> auto& { return p.traction_rod_height; });
  }
  TableEntries<P>(r, "anti_roll_bar", true)
      .number(
          "stiffness_N_m_per_rad", "N m/rad", Range::positive(),
          [](auto& p) -> auto& { return p.anti_roll_stiffness; });
  {
    TableEntries<P> l(r, "lateral_stop", true);
    l.number(
        "stiffness_N_per_m", "N/m", Range::positive(),
        [](auto& p) -> auto& { return p.lateral_stop_stiffness; });
    l.number(
        "clearance_m", "m", Range::non_negative(),
        [](auto& p) -> auto& { return p.lateral_stop_clearance; });
  }
  TableEntries<P>(r, "accelerometers", false)
      .number(
          "height_m", "m", Range::positive(),
          [](auto& p) -> auto& { return p.accelerometer_height; });
  return r;
}

ParameterRegistry<ThreePieceBogieParameters> make_three_piece_bogie_registry() {
  using P = ThreePieceBogieParameters;
  ParameterRegistry<P> r("three_piece_bogie");
  TableEntries<P>(r, "carbody", false)
      .body(
          [](auto& p) -> auto& { return p.carbody; }, false);
  TableEntries<P>(r, "bolster", false)
      .body(
          [](auto& p) -> auto& { return p.bolster; }, false);
  TableEntries<P>(r, "side_frame", false)
      .body(
          [](auto& p) -> auto& { return p.side_frame; }, false);
  TableEntries<P>(r, "wheelset", false)
      .body(
          [](auto& p) -> auto& { return p.wheelset; }, true);
  {
    TableEntries<P> g(r, "geometry", false);
    g.number(
        "bogie_half_distance_m", "m", Range::positive(),
        [](auto& p) -> auto& { return p.bogie_half_distance; });
    g.number(
        "wheelset_half_distance_m", "m", Range::positive(),
        [](auto& p) -> auto& { return p.wheelset_half_distance; });
    g.number(
        "side_frame_half_span_m", "m", Range::positive(),
        [](auto& p) -> auto& { return p.side_frame_half_span; });
  }
  {
    TableEntries<P> a(r, "adapter", false);
    a.vector3(
        "stiffness_N_per_m", "N/m", Range::positive(), kXyz,
        [](auto& p) -> auto& { return p.adapter_stiffness; });
    a.vector3(
        "damping_N_s_per_m", "N s/m", Range::non_negative(), kXyz,
        [](auto& p) -> auto& { return p.adapter_damping; });
    a.number(
        "roll_stiffness_N_m_per_rad", "N m/rad", Range::non_negative(),
        [](auto& p) -> auto& { return p.adapter_roll_stiffness; });
  }
  {
    TableEntries<P> n(r, "spring_nest", false);
    n.vector3(
        "stiffness_N_per_m", "N/m", Range::positive(), kXyz,
        [](auto& p) -> auto& { return p.nest_stiffness; });
    n.number(
        "half_length_m", "m", Range::non_negative(),
        [](auto& p) -> auto& { return p.nest_half_length; });
    n.number(
        "height_m", "m", Range::positive(), [](auto& p) -> auto& { return p.nest_height; });
    n.vector3(
        "second_stage_stiffness_N_per_m", "N/m", Range::non_negative(), kXyz,
        [](auto& p) -> auto& { return p.nest_second_stage_stiffness; });
    n.number(
        "second_stage_engagement_m", "m", Range::non_negative(),
        [](auto& p) -> auto& { return p.nest_second_stage_engagement; });
  }
  {
    TableEntries<P> w(r, "wedges", false);
    w.number(
        "friction_coefficient", "", Range::non_negative(),
        [](auto& p) -> auto& { return p.wedge_friction_coefficient; });
    w.number(
        "spring_stiffness_N_per_m", "N/m", Range::non_negative(),
        [](auto& p) -> auto& { return p.wedge_spring_stiffness; });
    w.number(
        "second_stage_spring_stiffness_N_per_m", "N/m", Range::non_negative(),
        [](auto& p) -> auto& { return p.wedge_second_stage_spring_stiffness; }, true);
    w.number(
        "spring_extra_height_m", "m", Range::non_negative(),
        [](auto& p) -> auto& { return p.wedge_spring_extra_height; });
    // In the file in degrees, in the struct in radians.
    w.converted(
        "angle_deg", "deg", Range{0.0, 90.0},
        [](const P& p) { return p.wedge_angle * 180.0 / std::numbers::pi; },
        [](P& p, double v) { p.wedge_angle = v * std::numbers::pi / 180.0; }, false,
        "the slope's angle from the vertical in (0, 90) deg");
    w.number(
        "half_length_m", "m", Range::positive(),
        [](auto& p) -> auto& { return p.wedge_half_length; });
    w.number(
        "height_m", "m", Range::positive(), [](auto& p) -> auto& { return p.wedge_height; });
    // One of the two friction laws (the reader checks which).
    w.number(
        "regularisation_velocity_m_per_s", "m/s", Range::positive(),
        [](auto& p) -> auto& { return p.friction_regularisation_velocity; }, true);
    w.number(
        "presliding_displacement_m", "m", Range::positive(),
        [](auto& p) -> auto& { return p.friction_presliding_displacement; }, true);
    w.number(
        "stick_damping_time_s", "s", Range::non_negative(),
        [](auto& p) -> auto& { return p.friction_stick_damping_time; }, true);
  }
  TableEntries<P>(r, "cross_bracing", true)
      .number(
          "stiffness_N_per_m", "N/m", Range::positive(),
          [](auto& p) -> auto& { return p.cross_bracing_stiffness; });
  {
    TableEntries<P> l(r, "lateral_stop", true);
    l.number(
        "stiffness_N_per_m", "N/m", Range::positive(),
        [](auto& p) -> auto& { return p.lateral_stop_stiffness; });
    l.number(
        "clearance_m", "m", Range::non_negative(),
        [](auto& p) -> auto& { return p.lateral_stop_clearance; });
  }
  {
    TableEntries<P> c(r, "centre_plate", false);
    c.vector3(
        "stiffness_N_per_m", "N/m", Range::positive(), kXyz,
        [](auto& p) -> auto& { return p.centre_plate_stiffness; });
    c.number(
        "height_m", "m", Range::positive(), [](auto& p) -> auto& { return p.centre_plate_height; });
    c.number(
        "friction_coefficient", "", Range::non_negative(),
        [](auto& p) -> auto& { return p.centre_plate_friction_coefficient; });
    c.number(
        "friction_radius_m", "m", Range::positive(),
        [](auto& p) -> auto& { return p.centre_plate_radius; });
  }
  {
    TableEntries<P> s(r, "side_bearers", false);
    s.number(
        "stiffness_N_per_m", "N/m", Range::positive(),
        [](auto& p) -> auto& { return p.side_bearer_stiffness; });
    s.number(
        "preload_N", "N", Range::non_negative(),
        [](auto& p) -> auto& { return p.side_bearer_preload; });
    s.number(
        "friction_coefficient", "", Range::non_negative(),
        [](auto& p) -> auto& { return p.side_bearer_friction_coefficient; });
    s.number(
        "half_span_m", "m", Range::positive(),
        [](auto& p) -> auto& { return p.side_bearer_half_span; });
    s.number(
        "stroke_m", "m", Range::positive(), [](auto& p) -> auto& { return p.side_bearer_stroke; });
  }
  TableEntries<P>(r, "accelerometers", false)
      .number(
          "height_m", "m", Range::positive(),
          [](auto& p) -> auto& { return p.accelerometer_height; });
  return r;
}

ParameterRegistry<WheelRailSetup> make_contact_registry() {
  using S = WheelRailSetup;
  ParameterRegistry<S> r("contact");
  TableEntries<S> c(r, "contact", false);
  // N of a 1:N inclination, 0 for a rail drawn inclined; the field is the angle (rad).
  c.converted(
      "rail_inclination_1_in", "", Range{5.0, kInf, true, false, true},
      [](const S& s) {
        return s.rail_inclination == 0.0 ? 0.0 : 1.0 / std::tan(s.rail_inclination);
      },
      [](S& s, double n) { s.rail_inclination = n == 0.0 ? 0.0 : std::atan(1.0 / n); }, false,
      "N of 1:N (>= 5, e.g. 40 or 20) or 0 for a rail profile drawn inclined");
  // Geometry in mm in the file, m in the struct.
  const auto mm = [&c](std::string_view key, double S::*field) {
    c.converted(
        key, "mm", Range::positive(), [field](const S& s) { return s.*field / kMm; },
        [field](S& s, double v) { s.*field = v * kMm; });
  };
  mm("gauge_mm", &S::gauge);
  mm("flange_back_mm", &S::flange_back);
  mm("gauge_depth_mm", &S::gauge_depth);
  mm("datum_from_back_mm", &S::datum_from_back);
  for (const auto& entry :
       {std::pair{"wheel", &S::wheel_material}, std::pair{"rail", &S::rail_material}}) {
    // Named copies: clang 14 cannot capture structured bindings.
    const char* side = entry.first;
    const auto material = entry.second;
    c.converted(
        fmt::format("{}_youngs_modulus_Pa", side), "Pa", Range::positive(),
        [material](const S& s) { return (s.*material).youngs_modulus; },
        [material](S& s, double v) { (s.*material).youngs_modulus = v; });
    c.converted(
        fmt::format("{}_poisson_ratio", side), "", Range{-1.0, 0.5, false, true},
        [material](const S& s) { return (s.*material).poisson_ratio; },
        [material](S& s, double v) { (s.*material).poisson_ratio = v; }, false,
        "a Poisson ratio in (-1, 0.5]");
  }
  c.number(
      "friction_coefficient", "", Range::positive(),
      [](auto& s) -> auto& { return s.settings.friction; });
  c.number(
      "shear_modulus_Pa", "Pa", Range::positive(),
      [](auto& s) -> auto& { return s.settings.shear_modulus; });
  c.number(
      "normal_damping_N_s_per_m", "N s/m", Range::non_negative(),
      [](auto& s) -> auto& { return s.settings.normal_damping; }, true);
  {
    TableEntries<S> p(r, "contact.polach", true);  // left out: 1, 1, 1, 0
    p.number(
        "k_a", "", Range::positive(), [](auto& s) -> auto& { return s.settings.polach.k_a; });
    p.number(
        "k_s", "", Range::positive(), [](auto& s) -> auto& { return s.settings.polach.k_s; });
    p.number(
        "A", "", Range::positive(),
        [](auto& s) -> auto& { return s.settings.polach.friction_ratio_a; });
    p.number(
        "B_s_per_m", "s/m", Range::non_negative(),
        [](auto& s) -> auto& { return s.settings.polach.friction_decay_b; });
  }
  {
    TableEntries<S> g(r, "contact.grid", true);  // left out: WheelRailSetup's grid
    using G = contact::ContactTableGrid;
    const auto axis = [&g](std::string_view key, std::string_view unit, double scale, Range range,
                           double G::*field) {
      g.converted(
          key, unit, range, [field, scale](const S& s) { return s.grid.*field / scale; },
          [field, scale](S& s, double v) { s.grid.*field = v * scale; });
    };
    axis("lateral_min_mm", "mm", kMm, Range::any(), &G::lateral_min);
    axis("lateral_max_mm", "mm", kMm, Range::any(), &G::lateral_max);
    axis("lateral_step_mm", "mm", kMm, Range::positive(), &G::lateral_step);
    axis("roll_min_mrad", "mrad", kMrad, Range::any(), &G::roll_min);
    axis("roll_max_mrad", "mrad", kMrad, Range::any(), &G::roll_max);
    axis("roll_step_mrad", "mrad", kMrad, Range::positive(), &G::roll_step);
  }
  return r;
}

ParameterRegistry<CouplerMounts> make_couplers_registry() {
  ParameterRegistry<CouplerMounts> r("couplers");
  TableEntries<CouplerMounts> c(r, "couplers", true);
  c.number(
      "front_pivot_m", "m", Range::positive(), [](auto& m) -> auto& { return m.front_pivot_x; });
  c.number(
      "rear_pivot_m", "m", Range::negative(), [](auto& m) -> auto& { return m.rear_pivot_x; });
  c.number(
      "height_m", "m", Range::positive(), [](auto& m) -> auto& { return m.height; });
  return r;
}

ParameterRegistry<ResistanceLaw> make_resistance_registry() {
  ParameterRegistry<ResistanceLaw> r("resistance");
  TableEntries<ResistanceLaw> t(r, "resistance", true);
  // w0 = a + b V + c V^2 in N/kN with V in km/h (each coefficient's unit is
  // N/kN per its power of km/h; the key names the result's).
  t.vector3("running_N_per_kN", "N/kN", Range::non_negative(), {"a", "b", "c"},
            [](auto& w) -> auto& { return w.running; });
  t.number(
      "curve_N_m_per_kN", "N m/kN", Range::non_negative(), [](auto& w) -> auto& { return w.curve; });
  t.number(
      "start_N_per_kN", "N/kN", Range::non_negative(), [](auto& w) -> auto& { return w.start; });
  return r;
}

ParameterRegistry<TractionUnit> make_traction_registry() {
  ParameterRegistry<TractionUnit> r("traction");
  TableEntries<TractionUnit> t(r, "traction", true);
  t.scaled("max_effort_kN", "kN", Range::positive(), 1e3, &TractionUnit::max_effort);
  t.scaled("power_kW", "kW", Range::positive(), 1e3, &TractionUnit::power);
  t.scaled("max_speed_kmh", "km/h", Range{0.0, 600.0}, 1.0 / 3.6, &TractionUnit::max_speed);
  t.scaled("electric_brake_kN", "kN", Range::non_negative(), 1e3, &TractionUnit::electric_brake,
           true);
  t.scaled("rate_kN_per_s", "kN/s", Range::positive(), 1e3, &TractionUnit::rate);
  return r;
}

ParameterRegistry<AirBrakeUnit> make_air_brake_registry() {
  ParameterRegistry<AirBrakeUnit> r("air_brake");
  TableEntries<AirBrakeUnit> t(r, "air_brake", true);
  t.scaled("pipe_length_m", "m", Range::positive(), 1.0, &AirBrakeUnit::pipe_length);
  t.scaled("pipe_diameter_mm", "mm", Range::positive(), 1e-3, &AirBrakeUnit::pipe_diameter);
  t.scaled("branch_volume_L", "L", Range::non_negative(), 1e-3, &AirBrakeUnit::branch_volume);
  t.scaled("auxiliary_volume_L", "L", Range::positive(), 1e-3, &AirBrakeUnit::auxiliary_volume);
  t.scaled("cylinder_volume_L", "L", Range::positive(), 1e-3, &AirBrakeUnit::cylinder_volume);
  t.scaled("cylinder_diameter_mm", "mm", Range::positive(), 1e-3, &AirBrakeUnit::cylinder_diameter);
  t.scaled("cylinders", "", Range::positive(), 1.0, &AirBrakeUnit::cylinders);
  t.scaled("rigging_ratio", "", Range::positive(), 1.0, &AirBrakeUnit::rigging_ratio);
  t.scaled("rigging_efficiency", "", Range{0.0, 1.0}, 1.0, &AirBrakeUnit::rigging_efficiency);
  t.scaled("shoes", "", Range::positive(), 1.0, &AirBrakeUnit::shoes);
  t.scaled("cylinder_pressure_ratio", "", Range{0.0, 1.0}, 1.0,
           &AirBrakeUnit::cylinder_pressure_ratio, true);
  return r;
}

std::string number_text(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{}", v);
}

// Edit distance between two paths (for the nearest known ones).
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// Why `path` is not a parameter of `template_name`, as specific as it can say.
[[noreturn]] void unknown_parameter(std::string_view template_name, std::string_view path) {
  const std::vector<ParameterInfo> all = list_parameters(template_name);
  const auto elements_of = [&all](std::string_view base) {
    const std::string open = std::string(base) + "[";
    return std::count_if(all.begin(), all.end(),
                         [&open](const ParameterInfo& i) { return i.path.rfind(open, 0) == 0; });
  };
  const std::size_t bracket = path.find('[');
  if (bracket != std::string_view::npos) {
    const std::string_view base = path.substr(0, bracket);
    if (const auto n = elements_of(base); n > 0) {
      throw std::invalid_argument(
          fmt::format("expected an index 1 to {} of {}, got {}", n, base, path.substr(bracket)));
    }
    if (std::any_of(all.begin(), all.end(),
                    [base](const ParameterInfo& i) { return i.path == base; }))
      throw std::invalid_argument(
          fmt::format("expected {} without an index (a single number), got '{}'", base, path));
  } else if (const auto n = elements_of(path); n > 0) {
    throw std::invalid_argument(
        fmt::format("expected an element of the array {}: {}[1] to {}[{}], got '{}'", path, path,
                    path, n, path));
  }
  std::vector<std::pair<std::size_t, std::string_view>> nearest;
  for (const ParameterInfo& i : all) nearest.emplace_back(edit_distance(path, i.path), i.path);
  const std::size_t shown = std::min<std::size_t>(3, nearest.size());
  std::partial_sort(nearest.begin(), nearest.begin() + static_cast<std::ptrdiff_t>(shown),
                    nearest.end());
  std::string names;
  for (std::size_t k = 0; k < shown; ++k) {
    if (k > 0) names.append(", ");
    names.append(nearest[k].second);
  }
  throw std::invalid_argument(
      fmt::format("unknown parameter '{}' of template {}; nearest known: {} "
                  "(of {}; list_parameters gives them all)",
                  path, template_name, names, all.size()));
}

const ParameterRegistry<TwoAxleBogieParameters>& registry_of(const VehicleParameters& v,
                                                             const TwoAxleBogieParameters&) {
  return v.template_name == "three_axle_bogie" ? three_axle_bogie_registry()
                                               : two_axle_bogie_registry();
}
const ParameterRegistry<ThreePieceBogieParameters>& registry_of(const VehicleParameters&,
                                                                const ThreePieceBogieParameters&) {
  return three_piece_bogie_registry();
}

// The struct of an optional table of `v` that `path` addresses; refused,
// naming the vehicle, when the vehicle has no such table.
template <class Vehicle, class Optional>
auto& optional_table(Vehicle& v, Optional& table, std::string_view which, std::string_view path) {
  if (!table)
    throw std::invalid_argument(fmt::format("expected a vehicle with {} table for {}, got none in {}",
                                            which, path, v.file.empty() ? v.name : v.file.string()));
  return *table;
}

// Calls fn(entry, target) for the entry of `path` and the struct it
// addresses in `v` (VehicleParameters, const or not).
template <class Vehicle, class Fn>
auto with_entry(Vehicle& v, std::string_view path, Fn&& fn) {
  if (path.rfind("contact.", 0) == 0) {
    if (const auto* e = contact_registry().find(path)) return fn(*e, v.setup);
  } else if (path.rfind("resistance.", 0) == 0) {
    if (const auto* e = resistance_registry().find(path))
      return fn(*e, optional_table(v, v.resistance, "a [resistance]", path));
  } else if (path.rfind("traction.", 0) == 0) {
    if (const auto* e = traction_registry().find(path))
      return fn(*e, optional_table(v, v.traction, "a [traction]", path));
  } else if (path.rfind("air_brake.", 0) == 0) {
    if (const auto* e = air_brake_registry().find(path))
      return fn(*e, optional_table(v, v.air_brake, "an [air_brake]", path));
  } else if (path.rfind("couplers.", 0) == 0) {
    if (const auto* e = couplers_registry().find(path))
      return fn(*e, optional_table(v, v.couplers, "a [couplers]", path));
  } else if (auto* two = std::get_if<TwoAxleBogieParameters>(&v.model)) {
    if (const auto* e = registry_of(v, *two).find(path)) return fn(*e, *two);
  } else if (auto* three = std::get_if<ThreePieceBogieParameters>(&v.model)) {
    if (const auto* e = registry_of(v, *three).find(path)) return fn(*e, *three);
  }
  unknown_parameter(v.template_name, path);
}

}  // namespace

bool ParameterRange::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (or_zero && v == 0.0) return true;
  const bool above = min_inclusive ? v >= min : v > min;
  const bool below = max_inclusive ? v <= max : v < max;
  return above && below;
}

std::string ParameterRange::text() const {
  return fmt::format("{}{}{}, {}{}", or_zero ? "0 or " : "", min_inclusive ? '[' : '(',
                     number_text(min), number_text(max), max_inclusive ? ']' : ')');
}

const ParameterRegistry<TwoAxleBogieParameters>& two_axle_bogie_registry() {
  static const ParameterRegistry<TwoAxleBogieParameters> r = make_two_axle_bogie_registry(false);
  return r;
}

const ParameterRegistry<TwoAxleBogieParameters>& three_axle_bogie_registry() {
  static const ParameterRegistry<TwoAxleBogieParameters> r = make_two_axle_bogie_registry(true);
  return r;
}

const ParameterRegistry<ThreePieceBogieParameters>& three_piece_bogie_registry() {
  static const ParameterRegistry<ThreePieceBogieParameters> r = make_three_piece_bogie_registry();
  return r;
}

const ParameterRegistry<WheelRailSetup>& contact_registry() {
  static const ParameterRegistry<WheelRailSetup> r = make_contact_registry();
  return r;
}

const ParameterRegistry<CouplerMounts>& couplers_registry() {
  static const ParameterRegistry<CouplerMounts> r = make_couplers_registry();
  return r;
}

const ParameterRegistry<ResistanceLaw>& resistance_registry() {
  static const ParameterRegistry<ResistanceLaw> r = make_resistance_registry();
  return r;
}

const ParameterRegistry<TractionUnit>& traction_registry() {
  static const ParameterRegistry<TractionUnit> r = make_traction_registry();
  return r;
}

const ParameterRegistry<AirBrakeUnit>& air_brake_registry() {
  static const ParameterRegistry<AirBrakeUnit> r = make_air_brake_registry();
  return r;
}

std::vector<ParameterInfo> list_parameters(std::string_view template_name) {
  std::vector<ParameterInfo> out;
  if (template_name == "two_axle_bogie")
    out = two_axle_bogie_registry().list();
  else if (template_name == "three_axle_bogie")
    out = three_axle_bogie_registry().list();
  else if (template_name == "three_piece_bogie")
    out = three_piece_bogie_registry().list();
  else
    throw std::invalid_argument(fmt::format(
        "expected a known template (two_axle_bogie, three_axle_bogie, three_piece_bogie), got '{}'",
        template_name));
  for (const auto& e : couplers_registry().entries()) out.push_back(e.info);
  for (const auto& e : resistance_registry().entries()) out.push_back(e.info);
  for (const auto& e : traction_registry().entries()) out.push_back(e.info);
  for (const auto& e : air_brake_registry().entries()) out.push_back(e.info);
  for (const auto& e : contact_registry().entries()) out.push_back(e.info);
  return out;
}

double get_parameter(const VehicleParameters& parameters, std::string_view path) {
  return with_entry(parameters, path,
                    [](const auto& entry, const auto& target) { return entry.get(target); });
}

void set_parameter(VehicleParameters& parameters, std::string_view path, double value) {
  with_entry(parameters, path, [value](const auto& entry, auto& target) {
    if (!entry.info.range.contains(value))
      throw std::invalid_argument(detail::out_of_range_message(entry.info, value));
    entry.set(target, value);
  });
}

namespace detail {

std::string out_of_range_message(const ParameterInfo& info, double value) {
  if (!info.expected.empty())
    return fmt::format("expected {}: {}, got {}", info.path, info.expected, value);
  return fmt::format("expected {} in {}{}{}, got {}", info.path, info.range.text(),
                     info.unit.empty() ? "" : " ", info.unit, value);
}

}  // namespace detail

}  // namespace railval::simulation::vehicle
