#include "sim/scenario/schema.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <tuple>
#include <utility>

#include "sim/core/errors.h"
#include "sim/core/units.h"
#include "sim/scenario/scenario_loader.h"
#include "sim/scenario/scenario_record.h"
#include "sim/scenario/servo_loader.h"

namespace gearsim::sim {
namespace {

// One row per key or group of keys that share their text (the wheels' keys, the meshes').
// Fields: table, names, unit, default, range, the range's unit, what follows the range, a range
// in words, meaning.
// clang-format off
const std::vector<KeyRow> kRowsBeforeToothContact = {
    // top
    {"top", {"extends"}, "-", "none", std::nullopt, "", "", "",
     "another scene file (relative to this one) to start from: its tree is read first and this file's keys are merged over it, mapping by mapping (a mapping whose `type` differs from the base's replaces it whole: a PID section does not leak into a state-feedback one); errors still point at the file and line where a key was written"},
    {"top", {"name"}, "-", "\"\"", std::nullopt, "", "", "",
     "label for reports"},
    {"top", {"plant"}, "-", "required", std::nullopt, "", "", "",
     "the plant, see below"},
    {"top", {"reference"}, "-", "required", std::nullopt, "", "", "",
     "the reference r(t)"},
    {"top", {"controller"}, "-", "required", std::nullopt, "", "", "",
     "the controller"},
    {"top", {"disturbance"}, "-", "none", std::nullopt, "", "", "",
     "additive voltage at the plant input"},
    {"top", {"simulation"}, "-", "see below", std::nullopt, "", "", "",
     "time steps and duration"},
    {"top", {"metrics"}, "-", "see below", std::nullopt, "", "", "",
     "settling band and pass/fail specs"},
    {"top", {"render"}, "-", "see below", std::nullopt, "", "", "",
     "the camera and the OpenGL back end of `--video` and `--frames`"},
    // simulation
    {"simulation", {"simulation.duration_s"}, "s", "", Bounds{0, 1e7, true, false}, "", "", "",
     "run length, an integer multiple of the control period and at least 10 of them; at most 10^7 control periods (the time series keeps one row each)"},
    {"simulation", {"simulation.physics_step_s"}, "s", "", Bounds{1e-7, 0.01, false, false}, "", "", "",
     "one Bullet step"},
    {"simulation", {"simulation.control_period_s"}, "s", "", Bounds{1e-7, 1, false, false}, "", "", "",
     "controller period, an integer multiple of the physics step; sensors are sampled and the command held over it"},
    {"simulation", {"simulation.step_scheme"}, "-", "servo `leapfrog`, maglev `symplectic_euler`", std::nullopt, "", "", "",
     "how gearsim's torques meet Bullet's step (docs/model.md, section 7a): `leapfrog`, Bullet's speeds read as half-step values, every speed reported and every torque taken at the step's start from the speed extrapolated there, the voltage averaged over the half steps around it, the first step a half kick (second order: 1.4e-5 deg off the exact solution of the linear lab loop at 1e-4 s); `symplectic_euler`, Bullet's own: the torques from the state and voltage at the step's start (first order: 4.6e-3 deg there); the maglev has only the latter"},
    {"simulation", {"simulation.rigid_ratios"}, "-", "`merged`", std::nullopt, "", "", "",
     "how a mesh without play at an end of the train (gearhead, load-sensor) meets Bullet (docs/model.md, section 7b): `merged`, the two wheels one link (inertia `J_mg + N^2 J_m`, the ratio exact; 45 % fewer instructions on the backlash scene); `rows`, each wheel its own link and the ratio a bilateral constraint row (the same trajectories to 3e-12 rad); the servo only"},
    {"simulation", {"simulation.max_physics_steps"}, "-", "", Bounds{1, 1e11, false, false}, "", "", "",
     "a run of more physics steps (duration_s / physics_step_s) is refused with the count it would take, before it starts; raise it for a long run on purpose"},
    // plant.servo
    {"plant.servo", {"plant.type"}, "-", "required", std::nullopt, "", "", "",
     "`servo`"},
    {"plant.servo", {"plant.motor"}, "-", "-", std::nullopt, "", "", "",
     "the DC motor"},
    {"plant.servo", {"plant.motor.resistance_ohm"}, "ohm", "", Bounds{0.001, 1000, false, false}, "", "", "",
     "armature resistance R"},
    {"plant.servo", {"plant.motor.inductance_H"}, "H", "", Bounds{0, 1, false, false}, "", "", "",
     "armature inductance L; 0 is the quasi-static design model (0.18e-3 is the real armature)"},
    {"plant.servo", {"plant.motor.torque_constant_Nm_per_A"}, "N m/A", "", Bounds{1e-5, 10, false, false}, "", "", "",
     "k_phi, also the back-EMF constant in V s/rad"},
    {"plant.servo", {"plant.motor.rotor_inertia_kg_m2"}, "kg m^2", "", Bounds{1e-10, 1, false, false}, "", "", "",
     "J_m"},
    {"plant.servo", {"plant.motor.friction_Nm_s_per_rad"}, "N m s/rad", "", Bounds{0, 10, false, false}, "", ", and b dt / J <= 1 for the bodies it brakes (J: the rotor with what is rigidly joined to it; the message gives the limit)", "",
     "b_m, viscous, on the rotor"},
    {"plant.servo", {"plant.gearhead"}, "-", "-", std::nullopt, "", "", "",
     "the motor's internal gearhead (rotor to motor gear, same sense)"},
    {"plant.servo", {"plant.gearhead.ratio"}, "-", "", Bounds{0.1, 1000, false, false}, "", "", "",
     "N"},
    {"plant.servo", {"plant.gearhead.backlash_deg", "plant.gearhead.backlash_rad"}, "deg / rad at the motor gear", "", Bounds{0, 30, false, false}, "deg", " (0.52 rad)", "",
     "play of the gearhead"},
    {"plant.servo", {"plant.gearhead.law"}, "-", "`dead_zone`", std::nullopt, "", "", "",
     "`dead_zone` or `elastic`, as for the meshes below (the gearhead has no teeth here)"},
    {"plant.servo", {"plant.gearhead.restitution"}, "-", "", Bounds{0, 1, false, false}, "", "", "",
     "as for the meshes below"},
    {"plant.servo", {"plant.gearhead.stiffness_Nm_per_rad"}, "N m/rad", "required for `elastic`", std::nullopt, "", "", "(0, 1e9] for `elastic`, else [0, 1e9]",
     "as for the meshes below"},
    {"plant.servo", {"plant.gearhead.damping_Nm_s_per_rad"}, "N m s/rad", "", Bounds{0, 1e6, false, false}, "", "", "",
     "as for the meshes below"},
    {"plant.servo", {"plant.gearhead.damper"}, "-", "`capped`", std::nullopt, "", "", "",
     "as for the meshes below"},
    {"plant.servo", {"plant.gears"}, "-", "-", std::nullopt, "", "", "",
     "the three external wheels: `plant.gears.motor` (on the gearhead output), `plant.gears.load` (carries the load; its angle is controlled), `plant.gears.sensor` (turns the potentiometer)"},
    {"plant.servo", {"plant.gears.motor", "plant.gears.load", "plant.gears.sensor"}, "-", "-", std::nullopt, "", "", "",
     "one wheel each, with the keys below"},
    {"plant.servo", {"plant.gears.motor.teeth", "plant.gears.load.teeth", "plant.gears.sensor.teeth"}, "-", "", Bounds{6, 1000, false, false}, "", "", "",
     "tooth count (>= 6); ratios and centre distances follow from them"},
    {"plant.servo", {"plant.gears.motor.module_mm", "plant.gears.motor.module_m", "plant.gears.load.module_mm", "plant.gears.load.module_m", "plant.gears.sensor.module_mm", "plant.gears.sensor.module_m"}, "mm / m", "", Bounds{0.05, 50, false, false}, "mm", "", "",
     "module; pitch radius = module x teeth / 2"},
    {"plant.servo", {"plant.gears.motor.face_width_mm", "plant.gears.motor.face_width_m", "plant.gears.load.face_width_mm", "plant.gears.load.face_width_m", "plant.gears.sensor.face_width_mm", "plant.gears.sensor.face_width_m"}, "mm / m", "", Bounds{0.5, 500, false, false}, "mm", "", "",
     "face width"},
    {"plant.servo", {"plant.gears.motor.pressure_angle_deg", "plant.gears.motor.pressure_angle_rad", "plant.gears.load.pressure_angle_deg", "plant.gears.load.pressure_angle_rad", "plant.gears.sensor.pressure_angle_deg", "plant.gears.sensor.pressure_angle_rad"}, "deg / rad", "", Bounds{10, 35, false, false}, "deg", "", "",
     "pressure angle alpha of the involute (wheels in mesh must agree)"},
    {"plant.servo", {"plant.gears.motor.addendum_coefficient", "plant.gears.load.addendum_coefficient", "plant.gears.sensor.addendum_coefficient"}, "-", "", Bounds{0.5, 1.5, false, false}, "", "", "",
     "h_a*: tip radius r + m (h_a* + x)"},
    {"plant.servo", {"plant.gears.motor.dedendum_coefficient", "plant.gears.load.dedendum_coefficient", "plant.gears.sensor.dedendum_coefficient"}, "-", "", Bounds{0.6, 2, false, false}, "", "", "",
     "h_f*: root radius r - m (h_f* - x); must exceed h_a*"},
    {"plant.servo", {"plant.gears.motor.profile_shift", "plant.gears.load.profile_shift", "plant.gears.sensor.profile_shift"}, "-", "", Bounds{-1, 1, false, false}, "", "", "",
     "profile shift coefficient x (tooth thickness m (pi/2 + 2 x tan alpha)); moves the teeth law's nominal centre distance (docs/model.md, \"Tooth geometry\")"},
    {"plant.servo", {"plant.gears.motor.thinning_mm", "plant.gears.motor.thinning_m", "plant.gears.load.thinning_mm", "plant.gears.load.thinning_m", "plant.gears.sensor.thinning_mm", "plant.gears.sensor.thinning_m"}, "mm / m", "", Bounds{0, 10, false, false}, "mm", "", "",
     "teeth law only: removed from the tooth's circular thickness at the reference circle (the thickness tolerance); refused on a wheel whose meshes use a lumped law"},
    {"plant.servo", {"plant.gears.motor.accuracy_grade", "plant.gears.load.accuracy_grade", "plant.gears.sensor.accuracy_grade"}, "-", "none (an exact wheel)", Bounds{1, 11, false, false}, "", "", "",
     "teeth law only: ISO 1328-1:2013 flank tolerance class; sets `runout_mm` to its F_rT = 0.9 F_pT and `pitch_deviation_mm` to its f_pT for the wheel's module and diameter (docs/model.md, \"Manufacturing errors\")"},
    {"plant.servo", {"plant.gears.motor.runout_mm", "plant.gears.motor.runout_m", "plant.gears.load.runout_mm", "plant.gears.load.runout_m", "plant.gears.sensor.runout_mm", "plant.gears.sensor.runout_m"}, "mm / m", "the grade's F_rT, else 0", Bounds{0, 1, false, false}, "mm", "", "",
     "teeth law only: radial runout F_r, taken as twice the toothed ring's eccentricity off the axis of rotation: the centre distance swings by +-F_r / 2 once a revolution"},
    {"plant.servo", {"plant.gears.motor.runout_phase_deg", "plant.gears.motor.runout_phase_rad", "plant.gears.load.runout_phase_deg", "plant.gears.load.runout_phase_rad", "plant.gears.sensor.runout_phase_deg", "plant.gears.sensor.runout_phase_rad"}, "deg / rad", "0", Bounds{-360, 360, false, false}, "deg", "", "",
     "where the eccentricity points in the wheel's frame, from tooth 0's centreline"},
    {"plant.servo", {"plant.gears.motor.pitch_deviation_mm", "plant.gears.motor.pitch_deviation_m", "plant.gears.load.pitch_deviation_mm", "plant.gears.load.pitch_deviation_m", "plant.gears.sensor.pitch_deviation_mm", "plant.gears.sensor.pitch_deviation_m"}, "mm / m", "the grade's f_pT, else 0", Bounds{0, 0.1, false, false}, "mm", "", "",
     "teeth law only: the limit of the single pitch deviations f_pt; each tooth is moved along the reference circle by a seeded pattern within it that closes the circle"},
    {"plant.servo", {"plant.gears.motor.error_seed", "plant.gears.load.error_seed", "plant.gears.sensor.error_seed"}, "-", "1", Bounds{0, 2147483647, false, false}, "", "", "",
     "seed of the single pitch deviations' pattern: the same seed gives the same wheel"},
    {"plant.servo", {"plant.gears.motor.youngs_modulus_GPa", "plant.gears.motor.youngs_modulus_Pa", "plant.gears.load.youngs_modulus_GPa", "plant.gears.load.youngs_modulus_Pa", "plant.gears.sensor.youngs_modulus_GPa", "plant.gears.sensor.youngs_modulus_Pa"}, "GPa / Pa", "206 (steel, ISO 6336's reference)", Bounds{0.1, 1000, false, false}, "GPa", "", "",
     "modulus of elasticity E of the wheel, for `tooth_stiffness: iso6336`: the stiffness scales with E_r = (2 E_1 E_2 / (E_1 + E_2)) / 206 GPa (polyamide about 3, brass 100)"},
    {"plant.servo", {"plant.gears.motor.mass_kg", "plant.gears.load.mass_kg", "plant.gears.sensor.mass_kg"}, "kg", "", Bounds{1e-4, 100, false, false}, "", "", "",
     "wheel mass"},
    {"plant.servo", {"plant.gears.motor.inertia_kg_m2", "plant.gears.load.inertia_kg_m2", "plant.gears.sensor.inertia_kg_m2"}, "kg m^2", "disc m r^2 / 2 at the pitch radius", Bounds{1e-12, 10, false, false}, "", "", "",
     "wheel inertia about its axis, if given"},
    {"plant.servo", {"plant.inertia_mode"}, "-", "`reflected_total`", std::nullopt, "", "", "",
     "`reflected_total`: the load gear takes `load_inertia_kg_m2` minus the motor and sensor wheels reflected to the load axis, so the train is exactly the J_l of docs/model.md; `per_wheel`: every wheel has its own inertia"},
    {"plant.servo", {"plant.load_inertia_kg_m2"}, "kg m^2", "", Bounds{1e-10, 10, false, false}, "", "", "",
     "J_l, all wheels reflected to the load axis (`reflected_total` only)"},
    {"plant.servo", {"plant.load_friction_Nm_s_per_rad"}, "N m s/rad", "", Bounds{0, 100, false, false}, "", ", and b dt / J <= 1 as for the rotor's (with the model error's friction added)", "",
     "b_l, viscous, on the load gear"},
    {"plant.servo", {"plant.meshes"}, "-", "-", std::nullopt, "", "", "",
     "the external meshes `plant.meshes.motor_load` (motor gear drives load gear) and `plant.meshes.load_sensor` (load gear drives sensor gear)"},
    {"plant.servo", {"plant.meshes.motor_load", "plant.meshes.load_sensor"}, "-", "-", std::nullopt, "", "", "",
     "one mesh each, with the keys below"},
    {"plant.servo", {"plant.meshes.motor_load.backlash_deg", "plant.meshes.motor_load.backlash_rad", "plant.meshes.load_sensor.backlash_deg", "plant.meshes.load_sensor.backlash_rad"}, "deg / rad at the driven wheel", "", Bounds{0, 30, false, false}, "deg", " (0.52 rad)", "",
     "total play; 0 is an exact ratio for the lumped laws. With `law: teeth` a value other than 0 is turned into the thinning of the mesh's outer wheel (the motor gear for `motor_load`, the sensor gear for `load_sensor`; the load gear is in both meshes) that gives this play at the centre distance error given; 0 leaves the play to the thinnings given"},
    {"plant.servo", {"plant.meshes.motor_load.law", "plant.meshes.load_sensor.law"}, "-", "`dead_zone`", std::nullopt, "", "", "",
     "`dead_zone`: rigid flank rows solved by Bullet's constraint solver; `elastic`: spring-damper outside the gap (Modelica ElastoBacklash: no pulling torque, no torque jump at contact); `teeth`: the involute teeth are Bullet collision shapes and the mesh is their contacts; the play follows from the thinnings and the centre distance error (docs/model.md, \"Tooth contact\")"},
    {"plant.servo", {"plant.meshes.motor_load.centre_distance_error_mm", "plant.meshes.motor_load.centre_distance_error_m", "plant.meshes.load_sensor.centre_distance_error_mm", "plant.meshes.load_sensor.centre_distance_error_m"}, "mm / m", "0", Bounds{-5, 5, false, false}, "mm", "", "",
     "teeth law only: the centre distance minus the one at which the unthinned wheels mesh without play; refused when the teeth would jam, interfere, or lose contact (contact ratio < 1)"},
    {"plant.servo", {"plant.meshes.motor_load.restitution", "plant.meshes.load_sensor.restitution"}, "-", "", Bounds{0, 1, false, false}, "", "", "",
     "dead zone and teeth: coefficient of restitution"},
    {"plant.servo", {"plant.meshes.motor_load.stiffness_Nm_per_rad", "plant.meshes.load_sensor.stiffness_Nm_per_rad"}, "N m/rad", "required for `elastic`", Bounds{0, 1e9, true, false}, "", "", "",
     "contact stiffness at the driven wheel; rejected when too stiff for the physics step (the message gives the limit)"},
    {"plant.servo", {"plant.meshes.motor_load.damping_Nm_s_per_rad", "plant.meshes.load_sensor.damping_Nm_s_per_rad"}, "N m s/rad", "", Bounds{0, 1e6, false, false}, "", "", "",
     "contact damping (elastic)"},
    {"plant.servo", {"plant.meshes.motor_load.damper", "plant.meshes.load_sensor.damper"}, "-", "`capped`", std::nullopt, "", "", "",
     "elastic law only: `capped`, the damping torque limited by the spring's, tau = max(0, k p + min(k p, d p')) (ElastoBacklash: no torque jump at first contact), or `linear`, the Kelvin-Voigt contact tau = max(0, k p + d p'), which pushes d p' from the first instant as the compliant teeth's contacts do (docs/model.md, section 4)"},
    {"plant.servo", {"plant.meshes.motor_load.tooth_stiffness", "plant.meshes.load_sensor.tooth_stiffness"}, "-", "`rigid`", std::nullopt, "", "", "",
     "teeth law only: `rigid` (Bullet's rigid contacts) or `iso6336`: compliant teeth, each pair a spring of ISO 6336-1's single stiffness c' (method B, from the wheels' teeth, shifts, basic rack and moduli) times the face width, falling to 0.75 c' at the ends of the path of contact so that the mesh's mean is ISO's c_gamma_alpha = c' (0.75 epsilon + 0.25) (docs/model.md, \"Tooth compliance\")"},
    {"plant.servo", {"plant.meshes.motor_load.tooth_stiffness_N_per_mm_um", "plant.meshes.load_sensor.tooth_stiffness_N_per_mm_um"}, "N/(mm um)", "none (`tooth_stiffness` decides)", Bounds{0, 1000, true, false}, "", "", "",
     "teeth law only: compliant teeth with this single stiffness c' instead of ISO 6336's (not with `tooth_stiffness`)"},
    {"plant.servo", {"plant.meshes.motor_load.tooth_damping_ratio", "plant.meshes.load_sensor.tooth_damping_ratio"}, "-", "0.1", Bounds{0, 1, false, false}, "", "", "",
     "compliant teeth: damping ratio zeta of the mesh's own mode; each pair's damping is 2 zeta / w_n times its stiffness, w_n = sqrt(c_gamma_alpha b / m_red)"},
    {"plant.servo", {"plant.meshes.motor_load.tooth_friction", "plant.meshes.load_sensor.tooth_friction"}, "-", "0", Bounds{0, 1, false, false}, "", "", "",
     "teeth law only: Coulomb friction coefficient mu on the flanks (Bullet's contact friction); the mesh then loses about mu H_v of the power it carries (docs/model.md, \"Tooth friction\")"},
    {"plant.servo", {"plant.sensor"}, "-", "-", std::nullopt, "", "", "",
     "the potentiometer on the sensor gear"},
    {"plant.servo", {"plant.sensor.gain_V_per_rad"}, "V/rad", "(180/pi) 5/176 = 1.627721 (5 V per 176 deg)", Bounds{-1000, 1000, false, false}, "", "", "",
     "K_T, per rad of load angle seen through the sensor gear"},
    {"plant.servo", {"plant.sensor.adc_bits"}, "-", "", Bounds{0, 32, false, false}, "", "", "",
     "ADC resolution; 0 = no quantization"},
    {"plant.servo", {"plant.sensor.adc_range_V"}, "V", "", Bounds{0, 1000, true, false}, "", "", "",
     "the ADC spans +-range"},
    {"plant.servo", {"plant.sensor.noise_std_V"}, "V", "", Bounds{0, 10, false, false}, "", "", "",
     "white Gaussian noise per sample"},
    {"plant.servo", {"plant.sensor.seed"}, "-", "", Bounds{0, 2147483647, false, false}, "", "", "",
     "noise seed: the same seed gives the same samples"},
    {"plant.servo", {"plant.amplifier"}, "-", "-", std::nullopt, "", "", "",
     "the power amplifier"},
    {"plant.servo", {"plant.amplifier.limit_V"}, "V", "", Bounds{0, 1000, true, false}, "", "", "",
     "output saturated to +-limit; the controller uses the same limits"},
    {"plant.servo", {"plant.solver_iterations"}, "-", "", Bounds{1, 1000, false, false}, "", "", "",
     "Gauss-Seidel iterations, used only if the exact row solver ever has to fall back"},
    {"plant.servo", {"plant.tooth_contact"}, "-", "-", std::nullopt, "", "", "",
     "how the teeth law sets Bullet up; read only when a mesh has `law: teeth` (docs/model.md, \"Tooth contact\", has the measurements behind the defaults)"},
    // the tooth_contact section's keys: ToothContactKeys() (servo_loader.cc)
};
// clang-format on

// ... and the rows after them.
// clang-format off
const std::vector<KeyRow> kRowsAfterToothContact = {
    {"plant.servo", {"plant.load_kick"}, "-", "none", std::nullopt, "", "", "",
     "an angular impulse on the load side at one instant, to knock a settled loop off its rest (the backlash study's perturbation run)"},
    {"plant.servo", {"plant.load_kick.time_s"}, "s", "", std::nullopt, "", "", "[0, duration_s)",
     "when: applied as a torque over the physics step that contains it"},
    {"plant.servo", {"plant.load_kick.speed_deg_s", "plant.load_kick.speed_rad_s"}, "deg/s / rad/s", "0 (no kick)", Bounds{-1e5, 1e5, false, false}, "", "", "",
     "size: the load side's (load and sensor gears') speed change if the motor-load mesh were open, J dw"},
    {"plant.servo", {"plant.model_error"}, "-", "none", std::nullopt, "", "", "",
     "a deliberate mismatch between the simulated servo and the model its controller is designed on"},
    {"plant.servo", {"plant.model_error.a_scale"}, "-", "", Bounds{0, 100, true, false}, "", ", and within [s_min, 100], s_min the scale at which the added friction would turn negative (1 with the default zero frictions: the nominal plant is then the least damped), and at most the scale whose added friction one physics step can still integrate (b dt / J <= 1: 76.99 for `servo_pid_backlash.yaml` at 1e-4 s; the refusal names the range)", "",
     "the simulated servo's a = A[1][1] = -(b_eq + (N k_phi)^2 / R) / J_eq is this times the nominal one (B unchanged), realized as extra viscous friction (s - 1) \\|a_nom\\| J_eq on the load axis; state-feedback gains are designed on the nominal model (docs/model.md: 1.1 and 1.2)"},
    // plant.maglev
    {"plant.maglev", {"plant.type"}, "-", "required", std::nullopt, "", "", "",
     "`maglev`"},
    {"plant.maglev", {"plant.mass_kg"}, "kg", "", Bounds{0.001, 10, false, false}, "", "", "",
     "m"},
    {"plant.maglev", {"plant.inductance_H"}, "H", "", Bounds{1e-4, 100, false, false}, "", ", and L + alpha in the same", "",
     "L (before alpha)"},
    {"plant.maglev", {"plant.alpha_H"}, "H", "0", Bounds{-100, 100, false, false}, "", ", and L + alpha in [1e-4, 100]", "",
     "per-student offset added to L"},
    {"plant.maglev", {"plant.resistance_ohm"}, "ohm", "", Bounds{0.001, 1000, false, false}, "", ", and R + beta in the same", "",
     "R (before beta)"},
    {"plant.maglev", {"plant.beta_ohm"}, "ohm", "0", Bounds{-1000, 1000, false, false}, "", ", and R + beta in [0.001, 1000]", "",
     "offset added to R"},
    {"plant.maglev", {"plant.force_constant_N_m2_per_A2"}, "N m^2/A^2", "", Bounds{1e-6, 1000, false, false}, "", ", and K_m + gamma in the same", "",
     "K_m (before gamma)"},
    {"plant.maglev", {"plant.gamma_N_m2_per_A2"}, "N m^2/A^2", "0", Bounds{-1000, 1000, false, false}, "", ", and K_m + gamma in [1e-6, 1000]", "",
     "offset added to K_m"},
    {"plant.maglev", {"plant.damping_N_s_per_m"}, "N s/m", "", Bounds{0, 1000, false, false}, "", "", "",
     "b"},
    {"plant.maglev", {"plant.gravity_m_s2"}, "m/s^2", "", Bounds{0.1, 30, false, false}, "", "", "",
     "g"},
    {"plant.maglev", {"plant.nominal_voltage_V"}, "V", "", std::nullopt, "", "", "strictly inside (max(min_V, 0), max_V): the driver must be able to hold and to correct the operating point",
     "V of the operating point"},
    {"plant.maglev", {"plant.ball_radius_mm", "plant.ball_radius_m"}, "mm / m", "", Bounds{1, 100, false, false}, "mm", "", "",
     "the ball (a 0.2 kg steel ball)"},
    {"plant.maglev", {"plant.floor_gap_mm", "plant.floor_gap_m"}, "mm / m", "", Bounds{0, 5000, true, false}, "mm", "", "",
     "magnet face to floor"},
    {"plant.maglev", {"plant.min_gap_mm", "plant.min_gap_m"}, "mm / m", "", Bounds{0.001, 10, false, false}, "mm", "", "",
     "the force law K_m i^2/h^2 is held at this gap (the ball then rests on the magnet face)"},
    {"plant.maglev", {"plant.restitution"}, "-", "", Bounds{0, 1, false, false}, "", "", "",
     "of the ball on the magnet and the floor"},
    {"plant.maglev", {"plant.amplifier"}, "-", "-", std::nullopt, "", "", "",
     "the coil driver"},
    {"plant.maglev", {"plant.amplifier.min_V"}, "V", "", Bounds{-1000, 1000, false, false}, "", ", below max_V", "",
     "lowest coil voltage (a unidirectional driver)"},
    {"plant.maglev", {"plant.amplifier.max_V"}, "V", "", Bounds{-1000, 1000, false, false}, "", ", above min_V", "",
     "highest coil voltage"},
    {"plant.maglev", {"plant.sensor"}, "-", "-", std::nullopt, "", "", "",
     "the gap sensor, sampled every control period"},
    {"plant.maglev", {"plant.sensor.noise"}, "-", "`none`", std::nullopt, "", "", "",
     "`none`, `white` (Gaussian, std `level`), `band_limited` (that white noise through a first-order high-pass at `cutoff_Hz`: noise above the cutoff) or `sine` (amplitude `level` at `frequency_Hz`, to measure its attenuation)"},
    {"plant.maglev", {"plant.sensor.level_mm", "plant.sensor.level_m"}, "mm / m", "", Bounds{0, 100, false, false}, "mm", "", "",
     "noise standard deviation or amplitude"},
    {"plant.maglev", {"plant.sensor.frequency_Hz"}, "Hz", "required for `sine`", std::nullopt, "", "", "[0, 1 / (2 control_period_s)): below the control Nyquist frequency",
     ""},
    {"plant.maglev", {"plant.sensor.cutoff_Hz"}, "Hz", "required for `band_limited`", std::nullopt, "", "", "[0, 1 / (2 control_period_s))",
     ""},
    {"plant.maglev", {"plant.sensor.seed"}, "-", "", Bounds{0, 2147483647, false, false}, "", "", "",
     "noise seed"},
    {"plant.maglev", {"plant.initial"}, "-", "-", std::nullopt, "", "", "",
     "the initial state"},
    {"plant.maglev", {"plant.initial.offset_mm", "plant.initial.offset_m"}, "mm / m", "0", Bounds{-5000, 5000, false, false}, "mm", "", "",
     "start at h_eq + offset"},
    {"plant.maglev", {"plant.initial.gap_mm", "plant.initial.gap_m"}, "mm / m", "h_eq", Bounds{-5000, 5000, false, false}, "mm", ", and the ball must start between the magnet face and the floor", "",
     "or start at this gap"},
    {"plant.maglev", {"plant.initial.speed_m_s"}, "m/s", "", Bounds{-10, 10, false, false}, "", "", "",
     "dh/dt"},
    {"plant.maglev", {"plant.initial.current_A"}, "A", "i_eq", Bounds{0, 1000, false, false}, "", "", "",
     "coil current"},
    // reference
    {"reference", {"reference.type"}, "-", "required", std::nullopt, "", "", "",
     "`step`, `steps` or `sine`"},
    {"reference", {"reference.time_s"}, "s", "1", Bounds{0, 1e7, false, false}, "", ", and at most duration_s - metrics.steady_state_window_s: the last change leaves the steady-state window inside the run", "",
     "step time (`step`), start of the sine (`sine`)"},
    {"reference", {"reference.amplitude_deg", "reference.amplitude_rad", "reference.amplitude_mm", "reference.amplitude_m"}, "loop unit", "required for `step`", Bounds{-3600, 3600, false, false}, "deg", " (ten turns of the load; its potentiometer reads less than one) or [-5000, 5000] mm", "",
     "step size, or sine amplitude"},
    {"reference", {"reference.steps"}, "-", "required for `steps`", std::nullopt, "", "", "",
     "list of `{time_s, value_deg}` in increasing time; each level holds until the next; metrics judge the last step"},
    {"reference", {"reference.steps[].time_s"}, "s", "required", Bounds{0, 1e7, false, false}, "", ", and at most duration_s - metrics.steady_state_window_s; at most 10000 steps", "",
     "when the level starts"},
    {"reference", {"reference.steps[].value_deg", "reference.steps[].value_rad", "reference.steps[].value_mm", "reference.steps[].value_m"}, "loop unit", "required", Bounds{-3600, 3600, false, false}, "deg", " (ten turns of the load) or [-5000, 5000] mm", "",
     "the level"},
    {"reference", {"reference.frequency_Hz"}, "Hz", "required for `sine`", std::nullopt, "", "", "(0, 1 / (2 control_period_s))",
     ""},
    {"reference", {"reference.offset_deg", "reference.offset_rad", "reference.offset_mm", "reference.offset_m"}, "loop unit", "0", std::nullopt, "", "", "as the amplitude",
     "sine offset (and value before the start)"},
    // disturbance
    {"disturbance", {"disturbance.type"}, "-", "`none`", std::nullopt, "", "", "",
     "`none`, `constant` or `sine`"},
    {"disturbance", {"disturbance.volts"}, "V", "", Bounds{-1000, 1000, false, false}, "", "", "",
     "level, or sine amplitude"},
    {"disturbance", {"disturbance.start_s"}, "s", "the reference's step time", Bounds{0, 1e7, false, false}, "", "; a start after the end of the run means no disturbance in it", "",
     "zero before"},
    {"disturbance", {"disturbance.frequency_Hz"}, "Hz", "required for `sine`", std::nullopt, "", "", "[0, 1 / (2 physics_step_s)): it is applied every physics step",
     ""},
    // controller.pid
    {"controller.pid", {"controller.type"}, "-", "required", std::nullopt, "", "", "",
     "`pid`, `transfer_function` (u = C(z) (r - y)), `cascade` (v = C1 (C2 (r - y) - y)), `state_feedback` (u = -K x^ + Nbar r) or `integral_state_feedback` (u = -K_I x_I - K x^, x_I' = y - r)"},
    {"controller.pid", {"controller.kp"}, "V/rad", "required", Bounds{0, 1e8, false, false}, "", "", "",
     "proportional gain"},
    {"controller.pid", {"controller.ki"}, "V/(rad s)", "0", Bounds{0, 1e8, false, false}, "", "", "",
     "integral gain"},
    {"controller.pid", {"controller.kd"}, "V s/rad", "0", Bounds{0, 1e8, false, false}, "", "", "",
     "derivative gain"},
    {"controller.pid", {"controller.derivative_filter_s"}, "s", "0", Bounds{0, 10, false, false}, "", "; 0 is an ideal derivative (improper C(s): `analyze` gives the loop C P, which is proper, and the sampled loop of the backward difference that runs)", "",
     "tau_L of kd s / (1 + tau_L s)"},
    {"controller.pid", {"controller.anti_windup"}, "-", "`back_calculation` (PID), `clamp` (others)", std::nullopt, "", "", "",
     "PID: `back_calculation` (integrator driven by ki (e - Ka (u - u_sat))), `clamp`, or `none`; transfer functions: `clamp` (a state update that would push the saturated output further is skipped) or `none`; state feedback: `clamp` (x_I is held while it would push the saturated command further) or `none`"},
    {"controller.pid", {"controller.back_calculation_gain"}, "rad/V (error per unit of command)", "0", Bounds{0, 1e8, false, false}, "", "", "",
     "Ka; the lab sizes it as 3 / (t_r ki)"},
    {"controller.pid", {"controller.derivative_discretization"}, "-", "`backward_euler`", std::nullopt, "", "", "",
     "PID: the D term's difference rule, `backward_euler` (stable for any tau_L), `forward_euler` (Simulink's default; needs tau_L > T/2) or `tustin` (needs tau_L > 0); equations in docs/model.md section 3"},
    {"controller.pid", {"controller.integrator_discretization"}, "-", "`forward_euler`", std::nullopt, "", "", "",
     "PID: the integrator's rule, `forward_euler` (u_k does not see e_k through it), `backward_euler` or `tustin`"},
    // controller.transfer_function
    {"controller.transfer_function", {"controller.tf"}, "-", "required for `transfer_function`", std::nullopt, "", "", "",
     "the block C(s); a list of blocks is their series connection (product)"},
    {"controller.transfer_function", {"controller.inner"}, "-", "required for `cascade`", std::nullopt, "", "", "",
     "C1, on v2 - y"},
    {"controller.transfer_function", {"controller.outer"}, "-", "required for `cascade`", std::nullopt, "", "", "",
     "C2, on r - y; its output v2 is the inner reference"},
    {"controller.transfer_function", {"controller.tf.num", "controller.tf.den", "controller.inner.num", "controller.inner.den", "controller.outer.num", "controller.outer.den"}, "-", "-", std::nullopt, "", "", "at most 64 coefficients each; the block (a series list: its product) proper, of order at most 12",
     "polynomials in s, highest power first: `num: [1, 2]` is s + 2"},
    {"controller.transfer_function", {"controller.tf.zeros", "controller.tf.poles", "controller.inner.zeros", "controller.inner.poles", "controller.outer.zeros", "controller.outer.poles"}, "rad/s", "-", std::nullopt, "", "", "",
     "real zeros and poles (s-plane), with `gain`: K prod(s - z) / prod(s - p)"},
    {"controller.transfer_function", {"controller.tf.gain", "controller.inner.gain", "controller.outer.gain"}, "-", "1", Bounds{-1e8, 1e8, false, false}, "", "", "",
     "K of the zeros/poles or time-constant form"},
    {"controller.transfer_function", {"controller.tf.zeros_rad_s", "controller.tf.poles_rad_s", "controller.inner.zeros_rad_s", "controller.inner.poles_rad_s", "controller.outer.zeros_rad_s", "controller.outer.poles_rad_s"}, "rad/s", "[]", std::nullopt, "", "", "",
     "corner frequencies of the time-constant form K prod(1 + s/z) / (s^t prod(1 + s/p))"},
    {"controller.transfer_function", {"controller.tf.integrators", "controller.inner.integrators", "controller.outer.integrators"}, "-", "0", Bounds{0, 3, false, false}, "", "", "",
     "t, integrators of the time-constant form"},
    {"controller.transfer_function", {"controller.discretization"}, "-", "`tustin`", std::nullopt, "", "", "",
     "`tustin` or `zoh`"},
    {"controller.transfer_function", {"controller.prewarp_Hz", "controller.prewarp_rad_s"}, "Hz / rad/s", "0", std::nullopt, "", "", "[0, 1 / (2 control_period_s)): tan(w T / 2) is infinite at Nyquist",
     "Tustin prewarp frequency; 0 = none"},
    // controller.state_feedback
    {"controller.state_feedback", {"controller.design"}, "-", "give this or `gain`", std::nullopt, "", "", "",
     "design from specs: Ackermann's formula (cross-checked by the eigenvector method)"},
    {"controller.state_feedback", {"controller.design.settling_time_s"}, "s", "required", Bounds{0, 1e4, true, false}, "", "", "",
     "t_s: sigma = 3 / t_s; feedforward poles -sigma +- j w_d, integral poles -2 sigma +- j w_d and -3 sigma, w_d = sigma sqrt(1 - xi^2) / xi; further states get -3 sigma, -4 sigma, ..."},
    {"controller.state_feedback", {"controller.design.damping"}, "-", "0.6", Bounds{0, 1, true, true}, "", "", "",
     "xi"},
    {"controller.state_feedback", {"controller.gain"}, "loop units", "give this or `design`", Bounds{-1e8, 1e8, false, false}, "", " for each entry", "",
     "explicit K, one entry per state"},
    {"controller.state_feedback", {"controller.reference_gain"}, "V per loop unit", "1 / (-C (A - B K)^-1 B)", Bounds{-1e8, 1e8, false, false}, "", "", "",
     "Nbar (`state_feedback` with an explicit gain)"},
    {"controller.state_feedback", {"controller.integral_gain"}, "V per (loop unit s)", "required with an explicit gain", Bounds{-1e8, 1e8, false, false}, "", "", "",
     "K_I (`integral_state_feedback`)"},
    {"controller.state_feedback", {"controller.estimator"}, "-", "observer", std::nullopt, "", "", "",
     "where x^ comes from"},
    {"controller.state_feedback", {"controller.estimator.type"}, "-", "`observer`", std::nullopt, "", "", "",
     "`observer`: current-estimator Luenberger observer on the ZOH model, fed with the saturated command; `filtered_derivative`: x^ = [y, s/(1 + tau s) y] (servo only); `ideal_state`: the simulation's true state, for comparison only (no real sensor gives it)"},
    {"controller.state_feedback", {"controller.estimator.speedup"}, "-", "5", Bounds{0, 1000, true, false}, "", "", "",
     "observer poles = this times the n slowest closed-loop poles"},
    {"controller.state_feedback", {"controller.estimator.poles_re", "controller.estimator.poles_im"}, "1/s", "-", std::nullopt, "", "", "",
     "explicit continuous observer poles (real and imaginary parts, conjugate pairs complete), instead of `speedup`"},
    {"controller.state_feedback", {"controller.estimator.derivative_filter_s"}, "s", "0.002", Bounds{0, 10, false, false}, "", "", "",
     "tau of the filtered derivative"},
    // render
    {"render", {"render.gl"}, "-", "`osmesa`", std::nullopt, "", "", "",
     "the off-screen OpenGL back end of `--video` and `--frames` (`gearsim run --gl` overrides it): `osmesa` (Mesa's OSMesa, libgearsim_pictures.so) or `egl` (a surfaceless EGL display with a core-profile 3.3 context, libgearsim_pictures_egl.so; Mesa removed OSMesa in 25.1). Without a GPU both are llvmpipe and draw the same pictures (the golden images pass on both)"},
    {"render", {"render.camera"}, "-", "`iso`", std::nullopt, "", "", "",
     "`front` (looking along -z: the gear faces, the maglev from the side), `top` (looking down -y) or `iso`; framed on the plant"},
    {"render", {"render.eye_m", "render.target_m"}, "m", "-", std::nullopt, "", "", "coordinates in [-100, 100], eye and target apart",
     "an explicit camera instead: where it is and what it looks at, `[x, y, z]` each, given together"},
    {"render", {"render.field_of_view_deg"}, "deg", "", Bounds{1, 150, true, true}, "", "", "",
     "vertical field of view"},
    // metrics
    {"metrics", {"metrics.settling_band_pct"}, "% of the step", "", Bounds{0, 100, true, false}, "", "", "",
     "relative settling band (give this or an absolute band)"},
    {"metrics", {"metrics.settling_band_deg", "metrics.settling_band_rad", "metrics.settling_band_mm", "metrics.settling_band_m"}, "loop unit", "-", Bounds{0, 3600, true, false}, "deg", " or (0, 5000] mm", "",
     "absolute settling band"},
    {"metrics", {"metrics.steady_state_window_s"}, "s", "", std::nullopt, "", "", "[control_period_s, duration_s]",
     "the final value is the mean output over this last window"},
    {"metrics", {"metrics.late_window_s"}, "s", "", std::nullopt, "", "", "[control_period_s, duration_s]",
     "tones (a sine disturbance, sine sensor noise) are measured at the true output over the whole periods that fit in this last window"},
    {"metrics", {"metrics.resolution_of_step"}, "-", "", Bounds{0, 0.01, false, false}, "", " (0: no rounding)", "",
     "the loop's resolution q = max(this x \\|step\\| (the settling band's half-width when there is no step), the sensor's quantum: an ADC's 2 adc_range_V / 2^adc_bits / \\|gain_V_per_rad\\|); an overshoot (its share of the step) or a steady-state error below q is reported, judged and plotted as 0, by `run` and by `analyze` (docs/model.md, section 5); metrics.json gives q as `resolution_deg` / `resolution_mm`"},
    {"metrics", {"metrics.raw_values"}, "-", "`omit`", std::nullopt, "", "", "",
     "`record`: metrics.json also keeps the overshoot and steady-state error before the rounding to q (`raw_overshoot_pct`, `raw_steady_state_error_deg`)"},
    {"metrics", {"metrics.hunting_window_s"}, "s", "min(1.5, half the time after the step)", std::nullopt, "", "", "[20 control_period_s, duration_s]",
     "the late window over which a run judges `specs.hunting_pp_deg` (1.5 s: the backlash study's)"},
    {"metrics", {"metrics.specs"}, "-", "none", std::nullopt, "", "", "",
     "limits to judge, each optional"},
    {"metrics", {"metrics.specs.disturbance_attenuation"}, "loop SI unit per V", "-", Bounds{0, 1e6, false, false}, "", " (the maglev design: 1e-3)", "",
     "pass if the output amplitude at a sine disturbance's frequency, per volt of it, is at most this"},
    {"metrics", {"metrics.specs.noise_attenuation"}, "-", "-", Bounds{0, 1e6, false, false}, "", " (the maglev design: 1e-5)", "",
     "pass if the true output's amplitude at a sine sensor noise's frequency, per unit of noise, is at most this"},
    {"metrics", {"metrics.specs.disturbance_below_Hz"}, "Hz", "-", std::nullopt, "", "", "(0, 1 / (2 control_period_s)) (the maglev design: 50)",
     "the band of `disturbance_attenuation` where a model scans it: `analyze` and `design tune` take the sampled loop's largest \\|y/d\\| over (0, f] (scanned from the plant's lowest analysis frequency); a run still judges at the sine it injects"},
    {"metrics", {"metrics.specs.noise_above_Hz"}, "Hz", "-", std::nullopt, "", "", "(0, 1 / (2 control_period_s)) (the maglev design: 1500)",
     "the band of `noise_attenuation`: the largest \\|y/n\\| from f to the control rate's Nyquist frequency 1 / (2 control_period_s), for `analyze` and `design tune`; a run judges at its sine"},
    {"metrics", {"metrics.specs.hunting_pp_deg"}, "deg", "-", Bounds{0, 3600, false, false}, "", "", "",
     "servo: pass if the load's hunting cycle is at most this peak to peak. A run judges the load angle's peak to peak over `hunting_window_s` (a cycle that coexists with rest needs `plant.load_kick` to be entered); `analyze` the exact map's largest attracting cycle at the play where the load rests; `design tune` holds every candidate to the exact map and `--verify` kicks the run (docs/model.md, section 5)"},
    {"metrics", {"metrics.specs.settling_time_s"}, "s", "-", Bounds{0, 10000000, false, false}, "", "", "",
     "pass if the settling time is at most this"},
    {"metrics", {"metrics.specs.overshoot_pct"}, "%", "-", Bounds{0, 1e4, false, false}, "", "", "",
     "pass if the overshoot is at most this"},
    {"metrics", {"metrics.specs.rise_time_s"}, "s", "-", Bounds{0, 10000000, false, false}, "", "", "",
     "pass if the 10-90 % rise time is at most this"},
    {"metrics", {"metrics.specs.steady_state_error_deg", "metrics.specs.steady_state_error_rad", "metrics.specs.steady_state_error_mm", "metrics.specs.steady_state_error_m"}, "loop unit", "-", Bounds{0, 3600, false, false}, "deg", " or [0, 5000] mm", "",
     "pass if the absolute steady-state error is at most this"},
};
// clang-format on

// A bound as a person writes it: 1e8 and 1e-4 rather than 100000000 and 0.0001.
// (By hand: std::regex trips GCC 12's -Wmaybe-uninitialized under the sanitizers.)
std::string BoundText(double value) {
  std::string text = fmt::format("{}", value);
  // An exponent without its + and leading zeros: 1e-05 -> 1e-5.
  if (const std::size_t e = text.find('e'); e != std::string::npos) {
    std::string exponent = text.substr(e + 1);
    const bool minus = !exponent.empty() && exponent[0] == '-';
    if (!exponent.empty() && (exponent[0] == '-' || exponent[0] == '+')) exponent.erase(0, 1);
    while (exponent.size() > 1 && exponent[0] == '0') exponent.erase(0, 1);
    text = text.substr(0, e + 1) + (minus ? "-" : "") + exponent;
  }
  const bool negative = text[0] == '-';
  const std::string digits = negative ? text.substr(1) : text;
  const std::string sign = negative ? "-" : "";
  // 10000 and more, or 0.0001 and less, as a power of ten.
  const bool big = digits.size() >= 5 && digits[0] == '1' &&
                   digits.find_first_not_of('0', 1) == std::string::npos;
  const bool small = digits.size() >= 6 && digits.rfind("0.000", 0) == 0 && digits.back() == '1' &&
                     digits.find_first_not_of('0', 2) == digits.size() - 1;
  if (big) return fmt::format("{}1e{}", sign, digits.size() - 1);
  if (small) return fmt::format("{}1e-{}", sign, digits.size() - 2);
  return text;
}

std::string RangeText(const KeyRow& row) {
  if (row.range) {
    const Bounds& b = *row.range;
    return fmt::format("{}{}, {}{}{}{}", b.low_open ? "(" : "[", BoundText(b.low),
                       BoundText(b.high), b.high_open ? ")" : "]",
                       row.range_unit.empty() ? "" : " ", row.range_unit) +
           std::string(row.range_note);
  }
  return std::string(row.range_text);
}

}  // namespace

const std::vector<KeyRow>& SchemaRows() {
  static const std::vector<KeyRow> rows = [] {
    std::vector<KeyRow> all = kRowsBeforeToothContact;
    const std::vector<KeyRow>& bound = ToothContactKeys().rows();
    all.insert(all.end(), bound.begin(), bound.end());
    all.insert(all.end(), kRowsAfterToothContact.begin(), kRowsAfterToothContact.end());
    return all;
  }();
  return rows;
}

const KeyRow* RowOf(std::string_view path) {
  static const std::map<std::string, const KeyRow*, std::less<>> by_name = [] {
    std::map<std::string, const KeyRow*, std::less<>> names;
    for (const KeyRow& row : SchemaRows()) {
      for (std::string_view key : row.keys) names.emplace(std::string(key), &row);
    }
    return names;
  }();
  // A block of a series list (controller.tf[2].gain) is listed as its section (controller.tf.gain).
  const std::string indexed = WithoutIndices(path);
  std::string plain = indexed;
  for (std::size_t at; (at = plain.find("[].")) != std::string::npos;) plain.erase(at, 2);
  for (const std::string& name : {indexed, plain}) {
    for (const char* suffix : {"", "_deg", "_mm", "_GPa"}) {
      const auto found = by_name.find(name + suffix);
      if (found != by_name.end()) return found->second;
    }
  }
  return nullptr;
}

Bounds SchemaRange(std::string_view path) {
  const KeyRow* row = RowOf(path);
  GEARSIM_DEMAND(row != nullptr && row->range.has_value());
  return *row->range;
}

std::vector<std::string_view> KeyTables() {
  std::vector<std::string_view> tables;
  for (const KeyRow& row : SchemaRows()) {
    if (tables.empty() || tables.back() != row.table) tables.push_back(row.table);
  }
  return tables;
}

namespace {

// A default the schema leaves to the structs: the value the record of a scene that gives nothing
// but what is required holds (the servo's, or the maglev's for its table), in the unit of the
// row's first name.
std::string RecordedDefault(const KeyRow& row) {
  static const YAML::Node servo = RecordScenarioTree(
      LoadScenarioText("plant: {type: servo}\nreference: {type: step, amplitude_deg: 1}\n"
                       "controller: {type: pid, kp: 1}\n",
                       "(the servo's defaults)"));
  // The tooth contact's settings are recorded only where a mesh has teeth.
  static const YAML::Node teeth = RecordScenarioTree(LoadScenarioText(
      "plant: {type: servo, meshes: {motor_load: {law: teeth}}}\n"
      "reference: {type: step, amplitude_deg: 1}\ncontroller: {type: pid, kp: 1}\n",
      "(the teeth law's defaults)"));
  static const YAML::Node maglev = RecordScenarioTree(
      LoadScenarioText("plant: {type: maglev}\nreference: {type: step, amplitude_mm: 1}\n"
                       "controller: {type: pid, kp: 1}\n",
                       "(the maglev's defaults)"));
  std::string name(row.keys.front());
  double factor = 1.0;
  std::string unit;
  for (const auto& [edge, si, per_si] :
       {std::tuple{"_deg", "_rad", 180.0 / kPi}, std::tuple{"_mm", "_m", 1e3}}) {
    const std::string_view e(edge);
    const std::string sibling = name.substr(0, name.size() - e.size()) + si;
    const bool pair = std::find(row.keys.begin(), row.keys.end(), sibling) != row.keys.end();
    if (pair && name.size() > e.size() && name.ends_with(e)) {
      name = name.substr(0, name.size() - e.size()) + si;
      factor = per_si;
      unit = std::string(" ") + (edge + 1);
    }
  }
  const bool tooth_contact = name.starts_with("plant.tooth_contact.");
  const YAML::Node& tree = row.table == "plant.maglev" ? maglev : tooth_contact ? teeth : servo;
  YAML::Node node;
  node.reset(tree);  // a handle on the tree; reset rebinds it, assigning would write into it
  std::size_t start = 0;
  for (std::size_t dot; start != std::string::npos;
       start = dot == std::string::npos ? dot : dot + 1) {
    dot = name.find('.', start);
    const YAML::Node next = std::as_const(node)[name.substr(start, dot - start)];
    if (!next.IsDefined()) throw std::runtime_error("no record of " + name);
    node.reset(next);
  }
  const double value = node.as<double>() * factor;
  return BoundText(factor == 1.0 ? value : std::stod(fmt::format("{:.9g}", value))) +
         (value == 0.0 ? "" : unit);
}

}  // namespace

std::vector<KeyDoc> KeyDocs() {
  std::vector<KeyDoc> docs;
  for (const KeyRow& row : SchemaRows()) {
    KeyDoc d{std::string(row.table),
             {row.keys.begin(), row.keys.end()},
             std::string(row.unit),
             row.default_text.empty() ? RecordedDefault(row) : std::string(row.default_text),
             RangeText(row),
             std::string(row.meaning)};
    docs.push_back(std::move(d));
  }
  return docs;
}

std::string KeyTable(std::string_view table) {
  std::string text = "| key | unit | default | meaning |\n|---|---|---|---|\n";
  for (const KeyDoc& d : KeyDocs()) {
    if (d.table != table) continue;
    std::string names;
    for (const std::string& key : d.names) {
      names += fmt::format("{}`{}`", names.empty() ? "" : ", ", key);
    }
    std::string meaning = d.meaning;
    if (!d.range_text.empty()) meaning += (meaning.empty() ? "range " : "; range ") + d.range_text;
    text += fmt::format("| {} | {} | {} | {} |\n", names, d.unit, d.default_text, meaning);
  }
  return text;
}

}  // namespace gearsim::sim
