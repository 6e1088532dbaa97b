// simulation/mujoco_plant.py MujocoPlant, from C++: the same MuJoCo calls in the same order.
#include "impedance_lab/plant/mujoco_plant.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>

#ifdef IMPEDANCE_LAB_MUJOCO
#include <dlfcn.h>

#include <mujoco/mujoco.h>
#endif

namespace impedance_lab {

#ifndef IMPEDANCE_LAB_MUJOCO

int mujoco_header_version() { return 0; }

struct MujocoPlant::Impl {};

MujocoPlant::MujocoPlant(std::shared_ptr<Robot> robot, std::shared_ptr<ContactLaw> contact,
                         const MujocoPlantOptions& options)
    : Plant(std::move(robot), std::move(contact), {}, PlantOptions{options.substeps}) {
  throw std::invalid_argument("the compiled engine was built without MuJoCo's headers");
}
MujocoPlant::~MujocoPlant() = default;
ContactForce MujocoPlant::sample(int, const Vec&, const Vec&) { return ContactForce(); }
void MujocoPlant::step(int, double, Vec&, Vec&, const Vec&) {}

#else

int mujoco_header_version() { return mjVERSION_HEADER; }

namespace {

// MuJoCo's functions this stage calls, from the library Python's mujoco loaded.
struct Api {
  decltype(&::mj_version) version = nullptr;
  decltype(&::mj_forward) forward = nullptr;
  decltype(&::mj_step) step = nullptr;
  decltype(&::mj_jacSite) jac_site = nullptr;
  decltype(&::mj_contactForce) contact_force = nullptr;
};

template <typename F>
void resolve(void* handle, const char* name, F& f) {
  f = reinterpret_cast<F>(dlsym(handle, name));
  if (f == nullptr) throw std::invalid_argument(std::string("libmujoco has no ") + name);
}

const Api& api(const std::string& path) {
  static std::mutex mutex;
  static std::map<std::string, Api> loaded;
  const std::lock_guard<std::mutex> lock(mutex);
  auto it = loaded.find(path);
  if (it != loaded.end()) return it->second;
  // RTLD_NOLOAD: only the library already in the process (Python's mujoco loaded it); the
  // handle is never closed, as Python's module never unloads it either.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_NOLOAD);
  if (handle == nullptr) {
    throw std::invalid_argument("MuJoCo's library " + path +
                                " is not loaded in this process (import mujoco first)");
  }
  Api a;
  resolve(handle, "mj_version", a.version);
  resolve(handle, "mj_forward", a.forward);
  resolve(handle, "mj_step", a.step);
  resolve(handle, "mj_jacSite", a.jac_site);
  resolve(handle, "mj_contactForce", a.contact_force);
  if (a.version() != mjVERSION_HEADER) {
    throw std::invalid_argument("MuJoCo's library is version " + std::to_string(a.version()) +
                                ", the compiled engine was built with the headers of " +
                                std::to_string(mjVERSION_HEADER));
  }
  return loaded.emplace(path, a).first->second;
}

}  // namespace

struct MujocoPlant::Impl {
  MujocoPlantOptions o;
  const Api& mj;
  mjModel* m;
  mjData* d;
  int nv, bodies;
  bool vector_space;
  int contact_k = -1;        // the sample whose contact settings are in the model
  RowMat jacp;               // the tool site's translational Jacobian, (3, nv)

  explicit Impl(const MujocoPlantOptions& options)
      : o(options), mj(api(options.library)), m(reinterpret_cast<mjModel*>(options.model)),
        d(reinterpret_cast<mjData*>(options.data)) {
    require(m != nullptr && d != nullptr, "MuJoCo plant: no model or data");
    require(reinterpret_cast<std::uintptr_t>(d->qpos) == o.qpos,
            "MuJoCo plant: mjData's layout differs from the headers the engine was built with");
    nv = m->nv;
    require(o.coord_q.size() == m->njnt && o.coord_nq.size() == m->njnt && m->nq == m->njnt,
            "MuJoCo plant: one coordinate per joint");
    require(o.site >= 0 && o.site < m->nsite, "MuJoCo plant: the tool site is out of range");
    require(o.plane < m->ngeom && o.substeps >= 1 && o.dt > 0.0, "MuJoCo plant: options");
    require(o.plane < 0 || m->npair >= 1, "MuJoCo plant: a wall needs its contact pair");
    require(!o.matched || o.plane >= 0, "MuJoCo plant: a matched contact needs a wall");
    require(o.plane_pos.rows() == 0 || o.plane_pos.cols() == 3, "MuJoCo plant: plane_pos");
    bodies = static_cast<int>(o.push_bodies.size());
    require(bodies == 0 || o.pushes.cols() == 6 * bodies, "MuJoCo plant: pushes' columns");
    for (int b = 0; b < bodies; ++b) {
      require(o.push_bodies[b] > 0 && o.push_bodies[b] < m->nbody, "MuJoCo plant: a push body");
    }
    vector_space = (o.coord_nq.array() == 1).all();
    jacp.resize(3, nv);
  }

  // MujocoPlant._load: (t, q, q̇) into mjData (a continuous joint's angle is atan2(s, c)).
  void load(double t, const Vec& q, const Vec& dq) {
    require(dq.size() == nv, "MuJoCo plant: q̇ has the wrong size");
    if (vector_space) {
      for (int j = 0; j < m->nq; ++j) d->qpos[j] = q[j];
    } else {
      for (int j = 0; j < m->nq; ++j) {
        const int i = o.coord_q[j];
        d->qpos[j] = o.coord_nq[j] == 1 ? q[i] : std::atan2(q[i + 1], q[i]);
      }
    }
    for (int j = 0; j < nv; ++j) d->qvel[j] = dq[j];
    d->time = t;
  }

  // MujocoPlant._set_contact: K_e(t_k) into the pair's solref, the plane to its place.
  void set_contact(int k) {
    if (k == contact_k) return;
    contact_k = k;
    if (o.plane_pos.rows() > 0) {
      require(k < o.plane_pos.rows(), "MuJoCo plant: the plane's table is shorter than the run");
      for (int c = 0; c < 3; ++c) m->geom_pos[3 * o.plane + c] = o.plane_pos(k, c);
    }
    if (o.matched) {
      require(k < o.stiffness.size(), "MuJoCo plant: the stiffness table is shorter than the run");
      m->pair_solref[0] = o.stiffness[k];
      m->pair_solref[1] = o.damping;
    }
  }

  // MujocoPlant._push: row r of the disturbances' table into xfrc_applied.
  void push(Eigen::Index r) {
    require(r < o.pushes.rows(), "MuJoCo plant: the disturbances' table is shorter than the run");
    for (int b = 0; b < bodies; ++b) {
      for (int c = 0; c < 6; ++c) d->xfrc_applied[6 * o.push_bodies[b] + c] = o.pushes(r, 6 * b + c);
    }
  }
};

MujocoPlant::MujocoPlant(std::shared_ptr<Robot> robot, std::shared_ptr<ContactLaw> contact,
                         const MujocoPlantOptions& options)
    : Plant(std::move(robot), std::move(contact), {}, PlantOptions{options.substeps}),
      impl_(std::make_unique<Impl>(options)) {
  require(this->robot().nv() == impl_->nv, "MuJoCo plant: the robot and the model differ in nv");
  require((options.plane >= 0) == (this->contact() != nullptr),
          "MuJoCo plant: a wall needs its contact law, free space none");
}

MujocoPlant::~MujocoPlant() = default;

ContactForce MujocoPlant::sample(int k, const Vec& q, const Vec& dq) {
  Impl& s = *impl_;
  const MujocoPlantOptions& o = s.o;
  mjModel* m = s.m;
  mjData* d = s.d;
  s.load(static_cast<double>(k) * o.dt, q, dq);
  // qfrc_applied holds the torque already: only step writes it
  if (s.bodies > 0) s.push(static_cast<Eigen::Index>(k) * o.substeps);
  if (o.plane >= 0) s.set_contact(k);
  s.mj.forward(m, d);
  s.mj.jac_site(m, d, s.jacp.data(), nullptr, o.site);
  for (int c = 0; c < 3; ++c) p_[c] = d->site_xpos[3 * o.site + c];
  if (o.plane < 0) return ContactForce();
  Vec3 on_robot = Vec3::Zero();
  mjtNum wrench[6];  // mj_contactForce's output, contact frame [N, N·m]
  for (int i = 0; i < d->ncon; ++i) {
    s.mj.contact_force(m, d, i, wrench);
    const mjtNum* frame = d->contact[i].frame;  // row-major; rows: normal, tangents
    // the force on geom2 from geom1, contact frame → world [N]; MuJoCo orders a pair by geom
    // type, so a cylinder's contact has the tool first
    const double sign = d->contact[i].geom1 == o.plane ? 1.0 : -1.0;
    for (int c = 0; c < 3; ++c) {
      const double f = frame[c] * wrench[0] + frame[3 + c] * wrench[1] + frame[6 + c] * wrench[2];
      on_robot[c] += sign * f;
    }
  }
  const Vec3 n = o.fixed_normal ? o.normal : contact()->normal_at(p_);
  ContactForce out;
  out.normal = std::max(n.dot(on_robot), 0.0);
  out.on_robot = on_robot;
  out.friction = -on_robot + out.normal * n;  // f_e + f_n n: the tangential part [N]
  return out;
}

void MujocoPlant::step(int k, double dt, Vec& q, Vec& v, const Vec& tau) {
  Impl& s = *impl_;
  const MujocoPlantOptions& o = s.o;
  mjModel* m = s.m;
  mjData* d = s.d;
  require(tau.size() == s.nv, "MuJoCo plant: τ has the wrong size");
  s.load(static_cast<double>(k) * o.dt, q, v);
  if (o.plane >= 0) s.set_contact(k);
  const double h = dt / o.substeps;
  if (h != m->opt.timestep) m->opt.timestep = h;
  for (int j = 0; j < s.nv; ++j) d->qfrc_applied[j] = tau[j];
  const Eigen::Index row = static_cast<Eigen::Index>(k) * o.substeps;
  for (int i = 0; i < o.substeps; ++i) {
    if (s.bodies > 0) s.push(row + i);  // once per MuJoCo step, at its start time
    s.mj.step(m, d);
  }
  if (s.vector_space) {
    for (int j = 0; j < m->nq; ++j) q[j] = d->qpos[j];
  } else {
    for (int j = 0; j < m->nq; ++j) {
      const int i = o.coord_q[j];
      if (o.coord_nq[j] == 1) {
        q[i] = d->qpos[j];
      } else {
        q[i] = std::cos(d->qpos[j]);
        q[i + 1] = std::sin(d->qpos[j]);
      }
    }
  }
  for (int j = 0; j < s.nv; ++j) v[j] = d->qvel[j];
}

#endif

}  // namespace impedance_lab
