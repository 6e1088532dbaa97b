// The robot as Pinocchio's own model: pinocchio.Model.saveToString() in Python, loadFromString
// here (Boost text archive). Every joint type, frame, inertia, armature, limit and the gravity
// cross over exactly as Python holds them. Its own file (Boost.Serialization of the joint
// variant); CMakeLists.txt compiles src/robot*.cpp as one unit, so Pinocchio is parsed once.
#include <pinocchio/serialization/model.hpp>

#include "robot_impl.hpp"

namespace impedance_lab {

pin::Model load_model(const std::string& text) {
  require(!text.empty(), "the robot has no model (RobotSpec.model is empty)");
  pin::Model model;
  model.loadFromString(text);
  return model;
}

}  // namespace impedance_lab
