#pragma once
// The servo train's parameters and what follows from them alone (inertias, ratios, layout, mesh
// geometry), apart from the Bullet train that runs them (gear_train.h): the mesh laws, the
// tooth contact and the probes read them without the train.

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "models/step_scheme.h"
#include "sim/core/gear_errors.h"
#include "sim/core/gear_geometry.h"
#include "sim/core/gear_mechanics.h"

namespace gearsim::models {

/// The bodies of the train, in the order of the kinematic chain.
enum class Body { kRotor = 0, kMotorGear, kLoadGear, kSensorGear };
inline constexpr std::array<const char*, 4> kBodyNames = {"rotor", "motor_gear", "load_gear",
                                                          "sensor_gear"};
/// The couplings, each from driver to driven.
enum class Mesh { kGearhead = 0, kMotorLoad, kLoadSensor };
inline constexpr std::array<const char*, 3> kMeshNames = {"gearhead", "motor_load", "load_sensor"};

/// A spur wheel: its involute cutting data (sim/core/gear_geometry.h) and its mass. Its inertia
/// is either given or that of a solid disc of the reference radius, m r^2 / 2.
struct GearSpec : InvoluteWheel {
  double mass_kg = 0.01;
  std::optional<double> inertia_kg_m2;  // about the wheel's own axis
  /// What the wheel's errors (InvoluteWheel's runout and tooth positions) were made from: an ISO
  /// 1328-1 class, if one was given, and the single pitch deviations' limit and seed
  /// (gear_errors.h: PitchPattern).
  std::optional<int> accuracy_grade;
  double pitch_deviation_m = 0.0;
  std::uint64_t error_seed = 1;
  bool has_errors() const { return runout_m > 0.0 || pitch_deviation_m > 0.0; }
  /// The wheel's modulus of elasticity, for the ISO 6336 tooth stiffness (steel by default).
  double youngs_modulus_Pa = kIso6336SteelModulus_Pa;

  double pitch_radius_m() const { return reference_radius_m(); }
  double inertia() const;
};

enum class ContactLaw {
  kDeadZone,  // rigid unilateral rows at both flanks, Bullet's constraint solver, restitution
  kElastic,   // spring-damper outside the gap (Modelica ElastoBacklash law)
  kTeeth,     // the involute teeth as Bullet collision shapes, real contacts (tooth_contact.h)
};

/// A teeth mesh's contacts: rigid (Bullet's rows with ERP), or compliant teeth whose pairs carry
/// ISO 6336-1's stiffness (computed from the wheels, or its single stiffness c' given) along the
/// path of contact (docs/model.md, "Tooth compliance").
enum class ToothStiffness { kRigid, kIso6336, kGiven };

/// The elastic law's damper (docs/model.md, section 4): capped at the spring torque, as
/// Modelica's ElastoBacklash (no torque jump at first contact), or linear, a Kelvin-Voigt contact
/// that pushes d p' from the first instant, as Bullet's compliant tooth contacts do.
enum class ElasticDamper { kCapped, kLinear };

/// The lumped laws reduce to the same exact bilateral ratio row when backlash_rad is 0. For the
/// teeth law the play follows from the wheels' thinning and the centre distance error, and
/// backlash_rad holds that computed play (MeshOf in gear_geometry.h).
struct MeshSpec {
  double backlash_rad = 0.0;  // total play, measured as angle at the driven wheel
  ContactLaw law = ContactLaw::kDeadZone;
  double restitution = 0.0;                       // dead_zone and teeth: e in [0, 1]
  double stiffness_Nm_per_rad = 0.0;              // elastic: k (torque at the driven wheel)
  double damping_Nm_s_per_rad = 0.0;              // elastic: d
  ElasticDamper damper = ElasticDamper::kCapped;  // elastic
  double centre_distance_error_m = 0.0;           // teeth: a - a_0
  ToothStiffness tooth_stiffness = ToothStiffness::kRigid;  // teeth
  double tooth_single_stiffness_N_per_mm_um = 0.0;          // kGiven: c'
  // Compliant teeth: zeta of the mesh's own mode; 0.1, within the 0.03 to 0.17 reported for
  // spur meshes.
  double tooth_damping_ratio = 0.1;
  double tooth_friction = 0.0;  // teeth: Coulomb's mu on the flanks
  bool compliant() const {
    return law == ContactLaw::kTeeth && tooth_stiffness != ToothStiffness::kRigid;
  }
};

/// How the teeth law sets up Bullet (docs/model.md, "Tooth contact", has the measurements that
/// chose the defaults). The world is scaled: every length is multiplied by world_scale inside
/// Bullet, whose collision tolerances are made for bodies of about a metre; joint angles, speeds,
/// inertias and torques are unchanged by the scaling (the joints are revolute).
struct ToothContactSettings {
  double world_scale = 100.0;
  double margin_m = 1e-6;  // collision margin, real metres; the cores of the teeth are inset by it
  double erp = 0.2;        // Bullet's contact ERP: share of a penetration removed per step
  double contact_band_m = 5e-6;  // flanks this close count as touching (contact state, pairs)
  int solver_iterations = 10;
  // A tooth pair is solved (speculatively) when it lies within `contact_band + speculation_reach
  // |gap speed| r_tip dt` (SpeculationThreshold): the steps' worth of approach looked ahead.
  double speculation_reach = 4.0;
};

enum class InertiaMode {
  kReflectedTotal,  // the load gear takes J_l minus the other wheels reflected to the load axis
  kPerWheel,        // every wheel has its own inertia (given or from geometry)
};

struct GearTrainParams {
  double rotor_inertia_kg_m2 = 3.87e-7;
  double rotor_friction_Nm_s_per_rad = 0.0;  // b_m
  double gearhead_ratio = 14.0;              // N: rotor angle / motor-gear angle, same sense
  MeshSpec gearhead;
  GearSpec motor_gear, load_gear, sensor_gear;
  InertiaMode inertia_mode = InertiaMode::kReflectedTotal;
  double load_axis_inertia_kg_m2 = 3.42e-5;  // J_l, used by kReflectedTotal
  double load_friction_Nm_s_per_rad = 0.0;   // b_l
  MeshSpec motor_load, load_sensor;
  int solver_iterations = 10;
  ToothContactSettings tooth_contact;
  /// What Bullet's speeds stand for (step_scheme.h): under kLeapfrog speed_rad_s and the friction
  /// and mesh damping torques use the speed extrapolated to the step's start, and the first step
  /// from a state set (construction, SetState) is a half kick (GearTrain::scheme()).
  StepScheme step_scheme = StepScheme::kSymplecticEuler;
  /// A rigid gearhead or load-sensor mesh (no play, a lumped law) as one link for the two wheels
  /// (the exact reduction of the ratio, docs/model.md section 7b), or as a bilateral row between
  /// two links. The teeth law always merges the rotor into the motor gear's link.
  bool merge_rigid_ratios = true;

  /// A mesh's spec, and a wheel's (the rotor is not a wheel: asking for it is a bug).
  const MeshSpec& mesh(Mesh m) const;
  MeshSpec& mesh(Mesh m);
  const GearSpec& gear(Body wheel) const;
  GearSpec& gear(Body wheel);

  /// True when a mesh uses the teeth law: Bullet then detects contacts and solves them with its
  /// sequential-impulse solver, and the rotor rides on the motor gear's link (a rigid gearhead
  /// is a ratio: one link of inertia J_mg + N^2 J_m).
  bool has_tooth_contact() const;

  /// The reduced inertia of a mesh's two sides, in driven-wheel coordinates; each side is every
  /// body joined to it through zero-play (rigid) meshes.
  double ReducedInertia(Mesh mesh) const;
  /// An elastic mesh with play: its contact's w_n dt = sqrt(k / J_reduced) dt (0 for the other
  /// laws). Stable up to 1 (Validate refuses more); a hunting period within about 0.1 % of the
  /// continuous law needs <= kAccurateElasticWnDt (docs/model.md section 4).
  double ElasticWnDt(Mesh mesh, double physics_step_s) const;

  /// Throws std::invalid_argument naming the field, e.g. when the wheels outweigh J_l.
  void Validate(double physics_step_s) const;
};

/// The w_n dt up to which the elastic law's hunting period stays within about 0.1 % of its
/// dt -> 0 limit (measured: BacklashPredictionTest.ElasticAccuracy); above it a run is
/// warned, and from 1 refused.
inline constexpr double kAccurateElasticWnDt = 0.07;

/// Bullet clamps every joint speed to this (its default, 100 rad/s, would silently cap the rotor,
/// which reaches 5 V / k_phi = 650 rad/s). Reaching it is reported as a failed run.
inline constexpr double kMaxJointSpeed_rad_s = 1e5;

/// Contact state of a mesh, as recorded: the transmitted torque accelerates the driven wheel in
/// its direction of travel (driving), opposes it (braking), or the teeth float in the play.
enum class ContactState { kBraking = -1, kFree = 0, kDriving = 1 };

/// Resolved inertias (kg m^2) of the four bodies, after InertiaMode.
std::array<double, 4> ResolveInertias(const GearTrainParams& params);

/// Signed kinematic ratio of each body to the load gear with zero play, in the signal sense:
/// angle_signal(body) = ratio * load angle. Rotor: N z_l / z_m, motor gear: z_l / z_m, etc.
std::array<double, 4> RatiosToLoad(const GearTrainParams& params);

/// Physical direction of each body relative to the load gear's positive sense (+1 or -1):
/// external meshes reverse rotation, the gearhead does not.
std::array<double, 4> PhysicalSense();

/// Where the wheels stand and how their teeth are turned at zero angles, shared by the contact
/// shapes and the renderer: the load gear at the origin, the motor gear at -a (motor-load centre
/// distance) on x, the sensor gear at +a (load-sensor) on x, axes along z. `phase_rad` is the
/// angle of a wheel's tooth 0 at zero joint angle, chosen so that every play is centred (the gap
/// is 0 in the middle of the play). Physical (not signal) angles, counter-clockwise about +z.
struct TrainLayout {
  std::array<std::array<double, 2>, 4> centre_m{};  // per body; the rotor shares the motor gear's
  std::array<double, 4> phase_rad{};
};
TrainLayout LayoutOf(const GearTrainParams& params);

/// The involute geometry of a mesh (motor_load or load_sensor) from its wheels and tolerances.
MeshGeometry MeshGeometryOf(const GearTrainParams& params, Mesh mesh);

/// A teeth mesh's play over one revolution of its driven wheel (gear_errors.h), at
/// kPlaySamplesPerRevolution places, the wheels at their layout phases; empty for a mesh with a
/// lumped law or whose wheels have no errors.
inline constexpr int kPlaySamplesPerRevolution = 360;
std::vector<PlayAtAngle> PlayAlongRevolutionOf(const GearTrainParams& params, Mesh mesh);
/// The same play where the load stands at `load_angle_rad` (the signal's sense), the driven
/// wheel turned by it at the ideal ratio; empty as above. Throws std::invalid_argument where the
/// teeth jam.
std::optional<PlayAtAngle> PlayAtLoadAngleOf(const GearTrainParams& params, Mesh mesh,
                                             double load_angle_rad);

/// J_eq and b_eq of the reduced model at the load axis: sum of J_i r_i^2 and b_i r_i^2.
double ReflectedInertiaAtLoad(const GearTrainParams& params);
/// The same sum split at the motor-load mesh: rotor and motor gear (driver side), load and sensor
/// gears (driven side).
struct SidesOfMotorLoad {
  double driver_kg_m2 = 0.0, driven_kg_m2 = 0.0;
};
SidesOfMotorLoad InertiasAcrossMotorLoad(const GearTrainParams& params);
double ReflectedFrictionAtLoad(const GearTrainParams& params);

}  // namespace gearsim::models
