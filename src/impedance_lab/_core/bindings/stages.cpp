// impedance_lab._engine.stages: sensor and actuator stages, the contact law, joint forces.
#include "bindings.hpp"
#include "impedance_lab/actuators/delay.hpp"
#include "impedance_lab/actuators/rate_limit.hpp"
#include "impedance_lab/actuators/saturation.hpp"
#include "impedance_lab/contact/cylinder_contact.hpp"
#include "impedance_lab/contact/plane_wall.hpp"
#include "impedance_lab/contact/sphere_contact.hpp"
#include "impedance_lab/plant/frame_wrench.hpp"
#include "impedance_lab/plant/joint_friction.hpp"
#include "impedance_lab/profiles/constant_wrench.hpp"
#include "impedance_lab/profiles/sine_wrench.hpp"
#include "impedance_lab/profiles/step_wrench.hpp"
#include "impedance_lab/profiles/table_wrench.hpp"
#include "impedance_lab/profiles/tabulated_wrench.hpp"
#include "impedance_lab/sensors/bias.hpp"
#include "impedance_lab/sensors/delay.hpp"
#include "impedance_lab/sensors/dropout.hpp"
#include "impedance_lab/sensors/gaussian.hpp"
#include "impedance_lab/sensors/lowpass.hpp"
#include "impedance_lab/sensors/quantization.hpp"
#include "impedance_lab/sensors/saturation.hpp"

namespace impedance_lab {

namespace {

template <typename Stage, typename Base, typename Options>
nb::class_<Stage, Base> bind_stage(nb::module_& m, const char* name, const char* doc) {
  return nb::class_<Stage, Base>(m, name, doc)
      .def(nb::init<const Options&>(), nb::arg("options"));
}

void init_sensors(nb::module_& m) {
  nb::class_<SensorStage>(m, "SensorStage", "One stage of the force sensor.")
      .def("reset", &SensorStage::reset)
      .def("state", &SensorStage::state, "Its memory, as its Python twin's state().")
      .def("set_state", &SensorStage::set_state, nb::arg("z"))
      .def("measure", &SensorStage::measure, nb::arg("k"), nb::arg("f"));
  nb::class_<GaussianNoiseOptions>(m, "GaussianNoiseOptions").def(nb::init<>())
      IL_RW_DOC(GaussianNoiseOptions, noise,
                "the noise drawn for each sample [N], world axes, (N + 1, 3)")
      IL_RW_DOC(GaussianNoiseOptions, active, "σ ≠ 0 (false: readings exact) [-]");
  bind_stage<GaussianNoise, SensorStage, GaussianNoiseOptions>(m, "GaussianNoise", "gaussian.py");
  nb::class_<BiasOptions>(m, "BiasOptions").def(nb::init<>())
      IL_RW_DOC(BiasOptions, value, "b, added to every reading [N], world axes");
  bind_stage<Bias, SensorStage, BiasOptions>(m, "Bias", "bias.py");
  nb::class_<LowPassOptions>(m, "LowPassOptions").def(nb::init<>())
      IL_RW_DOC(LowPassOptions, a, "a, the pole of y_k = a y_{k−1} + (1 − a) u_{k−1} [-]");
  bind_stage<LowPass, SensorStage, LowPassOptions>(m, "LowPass", "lowpass.py");
  nb::class_<SensorDelayOptions>(m, "SensorDelayOptions").def(nb::init<>())
      IL_RW_DOC(SensorDelayOptions, samples, "d, the delay in control periods [-]");
  bind_stage<SensorDelay, SensorStage, SensorDelayOptions>(m, "SensorDelay", "delay.py");
  nb::class_<DropoutOptions>(m, "DropoutOptions").def(nb::init<>())
      IL_RW_DOC(DropoutOptions, probability,
                "p, the probability of losing a reading (the last one read is held) [-]")
      IL_RW_DOC(DropoutOptions, uniform,
                "the stage's uniform draws in [0, 1), one per sample [-], (N + 1,)");
  bind_stage<Dropout, SensorStage, DropoutOptions>(m, "Dropout", "dropout.py")
      .def_prop_ro("lost", &Dropout::lost, "readings lost after the first, in the last run");
  nb::class_<QuantizationOptions>(m, "QuantizationOptions").def(nb::init<>())
      IL_RW_DOC(QuantizationOptions, step, "q, the reading's resolution [N]");
  bind_stage<Quantization, SensorStage, QuantizationOptions>(m, "Quantization", "quantization.py");
  nb::class_<SensorSaturationOptions>(m, "SensorSaturationOptions").def(nb::init<>())
      IL_RW_DOC(SensorSaturationOptions, limit, "each axis is clamped to [−limit, limit] [N]");
  bind_stage<SensorSaturation, SensorStage, SensorSaturationOptions>(m, "SensorSaturation",
                                                                      "saturation.py");
}

void init_actuators(nb::module_& m) {
  nb::class_<ActuatorStage>(m, "ActuatorStage", "One stage between τ and the plant.")
      .def("reset", &ActuatorStage::reset)
      .def("state", &ActuatorStage::state, nb::arg("nv"),
           "Its memory (a held torque of nv entries), as its Python twin's state().")
      .def("set_state", &ActuatorStage::set_state, nb::arg("z"), nb::arg("nv"))
      .def("apply", &ActuatorStage::apply, nb::arg("tau"));
  nb::class_<TorqueSaturationOptions>(m, "TorqueSaturationOptions").def(nb::init<>())
      IL_RW_DOC(TorqueSaturationOptions, limit, "τ_max, the largest |τ| per joint [N·m], (nv,)");
  bind_stage<TorqueSaturation, ActuatorStage, TorqueSaturationOptions>(m, "TorqueSaturation",
                                                                        "actuators/saturation.py");
  nb::class_<RateLimitOptions>(m, "RateLimitOptions").def(nb::init<>())
      IL_RW_DOC(RateLimitOptions, rate, "ρ, the largest |τ̇| per joint [N·m/s], (nv,)")
      IL_RW_DOC(RateLimitOptions, dt, "the stage's period T_s [s]");
  bind_stage<RateLimit, ActuatorStage, RateLimitOptions>(m, "RateLimit", "rate_limit.py");
  nb::class_<CommandDelayOptions>(m, "CommandDelayOptions").def(nb::init<>())
      IL_RW_DOC(CommandDelayOptions, samples, "d, the delay of τ in control periods [-]");
  bind_stage<CommandDelay, ActuatorStage, CommandDelayOptions>(m, "CommandDelay",
                                                                "actuators/delay.py");
}

void init_wrench_profiles(nb::module_& m) {
  nb::class_<WrenchProfile>(m, "WrenchProfile", "A force or torque of time, world axes.")
      .def("value", &WrenchProfile::value, nb::arg("t"), nb::arg("row"), nb::arg("j"));
  nb::class_<ConstantWrenchOptions>(m, "ConstantWrenchOptions").def(nb::init<>())
      IL_RW_DOC(ConstantWrenchOptions, value, "the force [N] or torque [N·m], world axes");
  bind_stage<ConstantWrench, WrenchProfile, ConstantWrenchOptions>(
      m, "ConstantWrench", "environment/disturbances/constant.py");
  nb::class_<SineWrenchOptions>(m, "SineWrenchOptions").def(nb::init<>())
      IL_RW_DOC(SineWrenchOptions, amplitude, "a, the amplitude [N | N·m], world axes")
      IL_RW_DOC(SineWrenchOptions, omega, "ω = 2π f, the angular frequency [rad/s]")
      IL_RW_DOC(SineWrenchOptions, phase, "φ, the phase [rad]")
      IL_RW_DOC(SineWrenchOptions, start, "t₀, when it starts [s] (zero before)");
  bind_stage<SineWrench, WrenchProfile, SineWrenchOptions>(m, "SineWrench",
                                                            "environment/disturbances/sine.py");
  nb::class_<StepWrenchOptions>(m, "StepWrenchOptions").def(nb::init<>())
      IL_RW_DOC(StepWrenchOptions, value, "the step's force [N] or torque [N·m], world axes")
      IL_RW_DOC(StepWrenchOptions, start, "when it is switched on [s]")
      IL_RW_DOC(StepWrenchOptions, end, "when it is switched off [s] (inf: never)");
  bind_stage<StepWrench, WrenchProfile, StepWrenchOptions>(m, "StepWrench",
                                                            "environment/disturbances/step.py");
  nb::class_<TableWrenchOptions>(m, "TableWrenchOptions").def(nb::init<>())
      IL_RW_DOC(TableWrenchOptions, times, "the table's times, strictly increasing [s], (m,)")
      IL_RW_DOC(TableWrenchOptions, values,
                "the force [N] or torque [N·m] at those times, world axes, (m, 3)");
  bind_stage<TableWrench, WrenchProfile, TableWrenchOptions>(m, "TableWrench",
                                                              "environment/disturbances/table.py");
  nb::class_<TabulatedWrenchOptions>(m, "TabulatedWrenchOptions").def(nb::init<>())
      IL_RW_DOC(TabulatedWrenchOptions, stage,
                "the wrench at each RK4 stage time t_i, t_i + h/2, t_i + h, x y z each [N | "
                "N·m], (N·substeps, 9)");
  bind_stage<TabulatedWrench, WrenchProfile, TabulatedWrenchOptions>(
      m, "TabulatedWrench", "environment/disturbances/profile.py");
}

}  // namespace

void init_stages(nb::module_& m) {
  init_sensors(m);
  init_actuators(m);
  nb::class_<ContactForce>(m, "ContactForce", "A contact law's force (world axes, [N]).")
      IL_RW(ContactForce, normal) IL_RW(ContactForce, on_robot) IL_RW(ContactForce, friction);
  nb::class_<ContactLaw>(m, "ContactLaw", "The force between the tool and the environment.")
      .def("at_sample", &ContactLaw::at_sample, nb::arg("k"))
      .def("force", &ContactLaw::force, nb::arg("p"), nb::arg("v"))
      .def("normal_at", &ContactLaw::normal_at, nb::arg("p"))
      .def("turning", &ContactLaw::turning);
  nb::class_<PlaneWallOptions>(m, "PlaneWallOptions").def(nb::init<>())
      IL_RW_DOC(PlaneWallOptions, normal, "n, the outward unit normal [-], world axes")
      IL_RW_DOC(PlaneWallOptions, offset, "n·point, the plane's offset along n [m]")
      IL_RW_DOC(PlaneWallOptions, damping, "B_e of eq. 3 [N·s/m]")
      IL_RW_DOC(PlaneWallOptions, stiffness_sample,
                "K_e(k T_s) of eq. 3 at the samples [N/m], (N + 1,)")
      IL_RW_DOC(PlaneWallOptions, stiffness_stage,
                "K_e at each RK4 stage time t_i, t_i + h/2, t_i + h [N/m], (N·substeps, 3)")
      IL_RW_DOC(PlaneWallOptions, plain,
                "fixed, flat and frictionless: eq. 3 exactly as printed [-]")
      IL_RW_DOC(PlaneWallOptions, point, "a point of the plane [m], world axes")
      IL_RW_DOC(PlaneWallOptions, friction, "μ, the Coulomb friction coefficient [-]")
      IL_RW_DOC(PlaneWallOptions, slip_speed, "v_s of the regularized friction law [m/s]")
      IL_RW_DOC(PlaneWallOptions, feature_along, "each step's or gap's unit tangent [-], (F, 3)")
      IL_RW_DOC(PlaneWallOptions, feature_start,
                "where each feature's band starts along its tangent [m], (F,)")
      IL_RW_DOC(PlaneWallOptions, feature_end,
                "where each feature's band ends along its tangent [m], (F,)")
      IL_RW_DOC(PlaneWallOptions, feature_depth,
                "each feature's extra depth [m] (NaN: a gap, no surface), (F,)")
      IL_RW_DOC(PlaneWallOptions, retreat_sample,
                "(r, ṙ), the plane's retreat at the samples [m, m/s], (N + 1, 2) (empty: fixed)")
      IL_RW_DOC(PlaneWallOptions, retreat_stage,
                "(r, ṙ) at each RK4 stage time [m, m/s], (N·substeps, 6)");
  bind_stage<PlaneWall, ContactLaw, PlaneWallOptions>(m, "PlaneWall", "environment/wall.py");
  // Curved surfaces (environment/surfaces/): eq. 3 along the local normal.
  nb::class_<CurvedContactOptions>(m, "CurvedContactOptions")
      IL_RW_DOC(CurvedContactOptions, damping, "B_e of eq. 3 along the local normal [N·s/m]")
      IL_RW_DOC(CurvedContactOptions, stiffness_sample, "K_e(k T_s) at the samples [N/m], (N + 1,)")
      IL_RW_DOC(CurvedContactOptions, stiffness_stage,
                "K_e at each RK4 stage time t_i, t_i + h/2, t_i + h [N/m], (N·substeps, 3)")
      IL_RW_DOC(CurvedContactOptions, friction, "μ, the Coulomb friction coefficient [-]")
      IL_RW_DOC(CurvedContactOptions, slip_speed, "v_s of the regularized friction law [m/s]");
  nb::class_<CurvedContact, ContactLaw>(m, "CurvedContact", "A contact law along n(p).")
      .def("signed_distance", &CurvedContact::signed_distance, nb::arg("p"));
  nb::class_<SphereContactOptions, CurvedContactOptions>(m, "SphereContactOptions")
      .def(nb::init<>())
      IL_RW_DOC(SphereContactOptions, center, "c, the sphere's center [m], world axes")
      IL_RW_DOC(SphereContactOptions, radius, "R, its radius [m]");
  bind_stage<SphereContact, CurvedContact, SphereContactOptions>(
      m, "SphereContact", "environment/surfaces/sphere.py");
  nb::class_<CylinderContactOptions, CurvedContactOptions>(m, "CylinderContactOptions")
      .def(nb::init<>())
      IL_RW_DOC(CylinderContactOptions, point, "a, a point of the axis [m], world axes")
      IL_RW_DOC(CylinderContactOptions, axis, "u, the axis' unit direction [-]")
      IL_RW_DOC(CylinderContactOptions, radius, "R, the radius [m]")
      IL_RW_DOC(CylinderContactOptions, side,
                "a unit vector normal to u, the normal used on the axis itself [-]");
  bind_stage<CylinderContact, CurvedContact, CylinderContactOptions>(
      m, "CylinderContact", "environment/surfaces/cylinder.py");
  nb::class_<JointForce>(m, "JointForce", "A joint torque besides the command.");
  nb::class_<JointFrictionOptions>(m, "JointFrictionOptions").def(nb::init<>())
      IL_RW_DOC(JointFrictionOptions, viscous,
                "b, the viscous friction per joint [N·m·s/rad], (nv,)")
      IL_RW_DOC(JointFrictionOptions, coulomb, "τ_c, the Coulomb friction per joint [N·m], (nv,)")
      IL_RW_DOC(JointFrictionOptions, slip_speed, "ω_s of the regularized Coulomb law [rad/s]");
  bind_stage<JointFriction, JointForce, JointFrictionOptions>(m, "JointFriction",
                                                               "simulation/plant.py");
  init_wrench_profiles(m);
  nb::class_<ExternalWrench>(m, "ExternalWrench", "A wrench on the plant besides the contact.");
  nb::class_<FrameWrenchOptions>(m, "FrameWrenchOptions").def(nb::init<>())
      IL_RW_DOC(FrameWrenchOptions, frame, "the frame's index in the plant's model [-]")
      IL_RW_DOC(FrameWrenchOptions, force, "f(t) on the frame [N], world axes (None: zero)")
      IL_RW_DOC(FrameWrenchOptions, torque, "m(t) on the frame [N·m], world axes (None: zero)");
  bind_stage<FrameWrench, ExternalWrench, FrameWrenchOptions>(m, "FrameWrench",
                                                               "environment/disturbances/wrench.py");
}

}  // namespace impedance_lab
