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
      IL_RW(GaussianNoiseOptions, noise) IL_RW(GaussianNoiseOptions, active);
  bind_stage<GaussianNoise, SensorStage, GaussianNoiseOptions>(m, "GaussianNoise", "gaussian.py");
  nb::class_<BiasOptions>(m, "BiasOptions").def(nb::init<>()) IL_RW(BiasOptions, value);
  bind_stage<Bias, SensorStage, BiasOptions>(m, "Bias", "bias.py");
  nb::class_<LowPassOptions>(m, "LowPassOptions").def(nb::init<>()) IL_RW(LowPassOptions, a);
  bind_stage<LowPass, SensorStage, LowPassOptions>(m, "LowPass", "lowpass.py");
  nb::class_<SensorDelayOptions>(m, "SensorDelayOptions").def(nb::init<>())
      IL_RW(SensorDelayOptions, samples);
  bind_stage<SensorDelay, SensorStage, SensorDelayOptions>(m, "SensorDelay", "delay.py");
  nb::class_<DropoutOptions>(m, "DropoutOptions").def(nb::init<>())
      IL_RW(DropoutOptions, probability) IL_RW(DropoutOptions, uniform);
  bind_stage<Dropout, SensorStage, DropoutOptions>(m, "Dropout", "dropout.py")
      .def_prop_ro("lost", &Dropout::lost, "readings lost after the first, in the last run");
  nb::class_<QuantizationOptions>(m, "QuantizationOptions").def(nb::init<>())
      IL_RW(QuantizationOptions, step);
  bind_stage<Quantization, SensorStage, QuantizationOptions>(m, "Quantization", "quantization.py");
  nb::class_<SensorSaturationOptions>(m, "SensorSaturationOptions").def(nb::init<>())
      IL_RW(SensorSaturationOptions, limit);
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
      IL_RW(TorqueSaturationOptions, limit);
  bind_stage<TorqueSaturation, ActuatorStage, TorqueSaturationOptions>(m, "TorqueSaturation",
                                                                        "actuators/saturation.py");
  nb::class_<RateLimitOptions>(m, "RateLimitOptions").def(nb::init<>())
      IL_RW(RateLimitOptions, rate) IL_RW(RateLimitOptions, dt);
  bind_stage<RateLimit, ActuatorStage, RateLimitOptions>(m, "RateLimit", "rate_limit.py");
  nb::class_<CommandDelayOptions>(m, "CommandDelayOptions").def(nb::init<>())
      IL_RW(CommandDelayOptions, samples);
  bind_stage<CommandDelay, ActuatorStage, CommandDelayOptions>(m, "CommandDelay",
                                                                "actuators/delay.py");
}

void init_wrench_profiles(nb::module_& m) {
  nb::class_<WrenchProfile>(m, "WrenchProfile", "A force or torque of time, world axes.")
      .def("value", &WrenchProfile::value, nb::arg("t"), nb::arg("row"), nb::arg("j"));
  nb::class_<ConstantWrenchOptions>(m, "ConstantWrenchOptions").def(nb::init<>())
      IL_RW(ConstantWrenchOptions, value);
  bind_stage<ConstantWrench, WrenchProfile, ConstantWrenchOptions>(
      m, "ConstantWrench", "environment/disturbances/constant.py");
  nb::class_<SineWrenchOptions>(m, "SineWrenchOptions").def(nb::init<>())
      IL_RW(SineWrenchOptions, amplitude) IL_RW(SineWrenchOptions, omega)
      IL_RW(SineWrenchOptions, phase) IL_RW(SineWrenchOptions, start);
  bind_stage<SineWrench, WrenchProfile, SineWrenchOptions>(m, "SineWrench",
                                                            "environment/disturbances/sine.py");
  nb::class_<StepWrenchOptions>(m, "StepWrenchOptions").def(nb::init<>())
      IL_RW(StepWrenchOptions, value) IL_RW(StepWrenchOptions, start)
      IL_RW(StepWrenchOptions, end);
  bind_stage<StepWrench, WrenchProfile, StepWrenchOptions>(m, "StepWrench",
                                                            "environment/disturbances/step.py");
  nb::class_<TableWrenchOptions>(m, "TableWrenchOptions").def(nb::init<>())
      IL_RW(TableWrenchOptions, times) IL_RW(TableWrenchOptions, values);
  bind_stage<TableWrench, WrenchProfile, TableWrenchOptions>(m, "TableWrench",
                                                              "environment/disturbances/table.py");
  nb::class_<TabulatedWrenchOptions>(m, "TabulatedWrenchOptions").def(nb::init<>())
      IL_RW(TabulatedWrenchOptions, stage);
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
      IL_RW(PlaneWallOptions, normal) IL_RW(PlaneWallOptions, offset)
      IL_RW(PlaneWallOptions, damping) IL_RW(PlaneWallOptions, stiffness_sample)
      IL_RW(PlaneWallOptions, stiffness_stage) IL_RW(PlaneWallOptions, plain)
      IL_RW(PlaneWallOptions, point) IL_RW(PlaneWallOptions, friction)
      IL_RW(PlaneWallOptions, slip_speed) IL_RW(PlaneWallOptions, feature_along)
      IL_RW(PlaneWallOptions, feature_start) IL_RW(PlaneWallOptions, feature_end)
      IL_RW(PlaneWallOptions, feature_depth) IL_RW(PlaneWallOptions, retreat_sample)
      IL_RW(PlaneWallOptions, retreat_stage);
  bind_stage<PlaneWall, ContactLaw, PlaneWallOptions>(m, "PlaneWall", "environment/wall.py");
  // Curved surfaces (environment/surfaces/): eq. 3 along the local normal.
  nb::class_<CurvedContactOptions>(m, "CurvedContactOptions")
      IL_RW(CurvedContactOptions, damping) IL_RW(CurvedContactOptions, stiffness_sample)
      IL_RW(CurvedContactOptions, stiffness_stage) IL_RW(CurvedContactOptions, friction)
      IL_RW(CurvedContactOptions, slip_speed);
  nb::class_<CurvedContact, ContactLaw>(m, "CurvedContact", "A contact law along n(p).")
      .def("signed_distance", &CurvedContact::signed_distance, nb::arg("p"));
  nb::class_<SphereContactOptions, CurvedContactOptions>(m, "SphereContactOptions")
      .def(nb::init<>()) IL_RW(SphereContactOptions, center)
      IL_RW(SphereContactOptions, radius);
  bind_stage<SphereContact, CurvedContact, SphereContactOptions>(
      m, "SphereContact", "environment/surfaces/sphere.py");
  nb::class_<CylinderContactOptions, CurvedContactOptions>(m, "CylinderContactOptions")
      .def(nb::init<>()) IL_RW(CylinderContactOptions, point) IL_RW(CylinderContactOptions, axis)
      IL_RW(CylinderContactOptions, radius) IL_RW(CylinderContactOptions, side);
  bind_stage<CylinderContact, CurvedContact, CylinderContactOptions>(
      m, "CylinderContact", "environment/surfaces/cylinder.py");
  nb::class_<JointForce>(m, "JointForce", "A joint torque besides the command.");
  nb::class_<JointFrictionOptions>(m, "JointFrictionOptions").def(nb::init<>())
      IL_RW(JointFrictionOptions, viscous) IL_RW(JointFrictionOptions, coulomb)
      IL_RW(JointFrictionOptions, slip_speed);
  bind_stage<JointFriction, JointForce, JointFrictionOptions>(m, "JointFriction",
                                                               "simulation/plant.py");
  init_wrench_profiles(m);
  nb::class_<ExternalWrench>(m, "ExternalWrench", "A wrench on the plant besides the contact.");
  nb::class_<FrameWrenchOptions>(m, "FrameWrenchOptions").def(nb::init<>())
      IL_RW(FrameWrenchOptions, frame) IL_RW(FrameWrenchOptions, force)
      IL_RW(FrameWrenchOptions, torque);
  bind_stage<FrameWrench, ExternalWrench, FrameWrenchOptions>(m, "FrameWrench",
                                                               "environment/disturbances/wrench.py");
}

}  // namespace impedance_lab
