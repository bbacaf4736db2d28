// QuadModel: load, validate, read the Airframe, and write every parameter the callbacks
// (plugin/callbacks.cc) need into the rotor actuators' prm arrays (plugin/rotor_params.h).
// Per-run state lives only in mjData (act = rotor speeds in bldc mode).
#include "plugin/quad_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <sstream>

#include "plugin/rotor_params.h"

namespace quadsim {
namespace {

using namespace rotor_params;  // NOLINT: the layout constants

constexpr const char* kRotorNames[4] = {"rotor1", "rotor2", "rotor3", "rotor4"};

// Custom numeric `name` (first element) or `fallback` when absent.
double Numeric(const mjModel* m, const char* name, double fallback, bool* present = nullptr) {
  const int id = mj_name2id(m, mjOBJ_NUMERIC, name);
  if (present != nullptr) *present = id >= 0 && m->numeric_size[id] >= 1;
  if (id < 0 || m->numeric_size[id] < 1) return fallback;
  return m->numeric_data[m->numeric_adr[id]];
}

std::string NameOf(const mjModel* m, int type, int id) {
  const char* n = mj_id2name(m, type, id);
  return n != nullptr ? std::string(n) : ("#" + std::to_string(id));
}

bool InSubtree(const mjModel* m, int body, int root) {
  while (body > 0) {
    if (body == root) return true;
    body = m->body_parentid[body];
  }
  return root == 0;
}

}  // namespace

std::unique_ptr<QuadModel> QuadModel::Load(const std::string& path) {
  InstallCallbacks();
  MujocoScope scope;
  char error[1024] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  if (m == nullptr) throw ModelError(path + ": MJCF load failed: " + error);
  std::unique_ptr<QuadModel> q(new QuadModel());
  q->m_ = m;
  q->name_ = path;
  q->Refresh();
  return q;
}

std::unique_ptr<QuadModel> QuadModel::LoadString(const std::string& xml, const std::string& name) {
  InstallCallbacks();
  MujocoScope scope;
  // mjVFS is ~2 MB: keep it off the stack.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const std::string file = "quadsim_inline.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), file.c_str(), static_cast<int>(xml.size())) != 0) {
    throw ModelError(name + ": cannot create the in-memory MJCF file");
  }
  const int idx = mj_findFileVFS(vfs.get(), file.c_str());
  std::memcpy(vfs->filedata[idx], xml.data(), xml.size());
  char error[1024] = "";
  mjModel* m = mj_loadXML(file.c_str(), vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (m == nullptr) throw ModelError(name + ": MJCF load failed: " + error);
  std::unique_ptr<QuadModel> q(new QuadModel());
  q->m_ = m;
  q->name_ = name;
  q->Refresh();
  return q;
}

std::unique_ptr<QuadModel> QuadModel::Clone() const {
  MujocoScope scope;
  std::unique_ptr<QuadModel> q(new QuadModel(*this));
  q->m_ = mj_copyModel(nullptr, m_);
  if (q->m_ == nullptr) throw ModelError(name_ + ": mj_copyModel failed");
  return q;
}

QuadModel::~QuadModel() {
  if (m_ != nullptr) mj_deleteModel(m_);
}

void QuadModel::SetMass(double mass_kg) {
  if (!(mass_kg > 0.0) || !std::isfinite(mass_kg)) {
    std::ostringstream os;
    os << name_ << ": SetMass: mass must be > 0 kg (got " << mass_kg << ")";
    throw ModelError(os.str());
  }
  MujocoScope scope;
  m_->body_mass[body_id_] = mass_kg;
  mjData* d = mj_makeData(m_);
  mj_setConst(m_, d);
  mj_deleteData(d);
  Refresh();
}

void QuadModel::SetMismatch(const PlantMismatch& mm) {
  MujocoScope scope;
  const Airframe before = airframe_;
  auto fail = [this](const std::string& what) { throw ModelError(name_ + ": mismatch: " + what); };
  if (mm.mass != 1.0 || (mm.inertia.array() != 1.0).any()) {
    mjModel* m = m_;
    for (int b = 0; b < m->nbody; ++b) {
      if (InSubtree(m, b, body_id_)) m->body_mass[b] *= mm.mass;
    }
    mjData* d = mj_makeData(m);
    mj_setConst(m, d);
    mj_deleteData(d);
    Refresh();
    // The scaled masses scale the bodies' parallel-axis terms too: the frame body's own inertia
    // takes up the difference to the target, so the mass factor alone keeps the inertia.
    const Eigen::Vector3d delta = before.inertia.cwiseProduct(mm.inertia) - airframe_.inertia;
    if ((delta.array() != 0.0).any()) {
      const mjtNum* q = m->body_iquat + 4 * body_id_;
      if (std::abs(q[0]) < 1.0 - 1e-12) {
        fail("the frame body's inertia is not aligned with its axes (use diaginertia)");
      }
      for (int k = 0; k < 3; ++k) {
        m->body_inertia[3 * body_id_ + k] += delta[k];
        if (!(m->body_inertia[3 * body_id_ + k] > 0.0)) {
          fail("the inertia factors leave the frame body a non-positive inertia");
        }
      }
      d = mj_makeData(m);
      mj_setConst(m, d);
      mj_deleteData(d);
    }
  }
  rotor_factors_ = mm;
  Refresh();
}

void QuadModel::SetMode(ActuationMode mode) {
  MujocoScope scope;
  mode_overridden_ = true;
  mode_override_ = mode;
  Refresh();
}

// Reading, validating and writing, in that order: the structure (bodies, joint, rotor
// actuators and sites), the <custom><numeric> parameters, the composite mass/COM/inertia and
// rotor geometry about the COM, the airframe's own validation, and finally the callbacks'
// parameters written into the rotor actuators. Throws ModelError before writing anything.
void QuadModel::Refresh() {
  ReadStructure();
  Airframe af = rotor_factors_.ApplyRotorFactors(ReadParameters());
  const AeroParams aero = ReadAero();
  ReadComposite(&af);
  const std::string invalid = af.Validate();
  if (!invalid.empty()) throw ModelError(name_ + ": invalid airframe: " + invalid);
  airframe_ = af;
  aero_ = aero;
  WriteParameters();
}

AeroParams QuadModel::ReadAero() const {
  const mjModel* m = m_;
  auto fail = [this](const std::string& what) { throw ModelError(name_ + ": " + what); };
  AeroParams p;
  const int id = mj_name2id(m, mjOBJ_NUMERIC, "quadsim_drag_body");
  if (id >= 0) {
    if (m->numeric_size[id] != 3) fail("<numeric name=\"quadsim_drag_body\"> needs 3 values (x y z)");
    for (int k = 0; k < 3; ++k) p.body_drag[k] = m->numeric_data[m->numeric_adr[id] + k];
  }
  p.rotor_drag = Numeric(m, "quadsim_drag_rotor", 0.0);
  p.rotor_radius = Numeric(m, "quadsim_rotor_radius", 0.0);
  auto nonneg = [&fail](const char* numeric, double v) {
    if (!std::isfinite(v) || v < 0.0) {
      std::ostringstream os;
      os << "<numeric name=\"" << numeric << "\"> must be >= 0 (got " << v << ")";
      fail(os.str());
    }
  };
  for (int k = 0; k < 3; ++k) nonneg("quadsim_drag_body", p.body_drag[k]);
  nonneg("quadsim_drag_rotor", p.rotor_drag);
  nonneg("quadsim_rotor_radius", p.rotor_radius);
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] != 0 || m->geom_type[g] != mjGEOM_PLANE) continue;
    p.floor_z = std::max(p.floor_z, static_cast<double>(m->geom_pos[3 * g + 2]));
  }
  return p;
}

void QuadModel::ReadStructure() {
  mjModel* m = m_;
  const std::string& f = name_;
  auto fail = [&f](const std::string& what) { throw ModelError(f + ": " + what); };
  // --- structure
  body_id_ = mj_name2id(m, mjOBJ_BODY, "quadrotor");
  if (body_id_ < 0) fail("<body name=\"quadrotor\"> not found");
  if (m->body_parentid[body_id_] != 0) fail("<body name=\"quadrotor\"> must be a child of <worldbody>");
  if (m->body_jntnum[body_id_] < 1 || m->jnt_type[m->body_jntadr[body_id_]] != mjJNT_FREE) {
    fail("<body name=\"quadrotor\"> needs a free joint (<freejoint/>) as its first joint");
  }
  if (m->body_jntnum[body_id_] != 1) fail("<body name=\"quadrotor\"> must have only its free joint");
  for (int b = 0; b < m->nbody; ++b) {
    if (b != body_id_ && InSubtree(m, b, body_id_) && m->body_jntnum[b] != 0) {
      fail("<body name=\"" + NameOf(m, mjOBJ_BODY, b) +
           "\"> below \"quadrotor\" has a joint; payloads must be welded (no joint)");
    }
  }
  const int jnt = m->body_jntadr[body_id_];
  qpos_adr_ = m->jnt_qposadr[jnt];
  qvel_adr_ = m->jnt_dofadr[jnt];
  if (m->nuserdata < 1) {
    fail("<size nuserdata> must be >= 1 (userdata[0] holds the run context), got " +
         std::to_string(m->nuserdata));
  }

  // --- actuators and sites
  int rotors_found = 0;
  for (int i = 0; i < 4; ++i) {
    actuator_ids_[i] = mj_name2id(m, mjOBJ_ACTUATOR, kRotorNames[i]);
    if (actuator_ids_[i] >= 0) ++rotors_found;
  }
  int on_body = 0;  // actuators transmitting to the quadrotor's sites or joint
  for (int a = 0; a < m->nu; ++a) {
    const int trn = m->actuator_trntype[a];
    const int t = m->actuator_trnid[2 * a];
    if ((trn == mjTRN_SITE && InSubtree(m, m->site_bodyid[t], body_id_)) ||
        ((trn == mjTRN_JOINT || trn == mjTRN_JOINTINPARENT) && t == jnt)) {
      ++on_body;
    }
  }
  if (rotors_found != 4 || on_body != 4) {
    std::ostringstream os;
    os << "<actuator>: expected exactly 4 actuators rotor1..rotor4 acting on \"quadrotor\" (found "
       << rotors_found << " named rotorN, " << on_body << " acting on the body, nu = " << m->nu
       << ")";
    for (int i = 0; i < 4; ++i) {
      if (actuator_ids_[i] < 0) os << "; actuator \"" << kRotorNames[i] << "\" missing";
    }
    fail(os.str());
  }
  for (int i = 0; i < 4; ++i) {
    const int a = actuator_ids_[i];
    const std::string el = std::string("<actuator name=\"") + kRotorNames[i] + "\">";
    site_ids_[i] = mj_name2id(m, mjOBJ_SITE, kRotorNames[i]);
    if (site_ids_[i] < 0) fail(std::string("rotor site <site name=\"") + kRotorNames[i] + "\"> not found");
    if (!InSubtree(m, m->site_bodyid[site_ids_[i]], body_id_)) {
      fail(std::string("<site name=\"") + kRotorNames[i] + "\"> must be on body \"quadrotor\"");
    }
    if (m->actuator_trntype[a] != mjTRN_SITE || m->actuator_trnid[2 * a] != site_ids_[i]) {
      fail(el + " must use site=\"" + kRotorNames[i] + "\"");
    }
    if (m->actuator_dyntype[a] != mjDYN_USER || m->actuator_gaintype[a] != mjGAIN_USER ||
        m->actuator_biastype[a] != mjBIAS_USER) {
      fail(el + " needs dyntype=\"user\" gaintype=\"user\" biastype=\"user\"");
    }
    const mjtNum* gear = m->actuator_gear + 6 * a;
    if (gear[0] != 0 || gear[1] != 0 || gear[2] != 1 || gear[3] != 0 || gear[4] != 0 ||
        gear[5] == 0) {
      fail(el + " gear must be \"0 0 1 0 0 +-K_D/K_T\" (thrust along the site z axis)");
    }
    yaw_sign_[i] = gear[5] > 0 ? 1.0 : -1.0;
    act_adr_[i] = a - (m->nu - m->na);
    if (act_adr_[i] < 0) fail(el + " has no activation state");
  }
}

Airframe QuadModel::ReadParameters() const {
  const mjModel* m = m_;
  const std::string& f = name_;
  auto fail = [&f](const std::string& what) { throw ModelError(f + ": " + what); };
  // --- parameters from <custom><numeric>, Table 5-1 defaults
  Airframe af = Airframe::Thesis();
  af.k_t = Numeric(m, "quadsim_k_t", af.k_t);
  af.k_d = Numeric(m, "quadsim_k_d", af.k_d);
  af.j_r = Numeric(m, "quadsim_j_r", af.j_r);
  af.omega_max = Numeric(m, "quadsim_omega_max", af.omega_max);
  af.motor.a0 = Numeric(m, "quadsim_motor_a0", af.motor.a0);
  af.motor.a1 = Numeric(m, "quadsim_motor_a1", af.motor.a1);
  af.motor.a2 = Numeric(m, "quadsim_motor_a2", af.motor.a2);
  af.motor.d = Numeric(m, "quadsim_motor_d", af.motor.d);
  af.motor.v_max = Numeric(m, "quadsim_v_max", 0.0);
  const double mode_num = Numeric(m, "quadsim_mode", 0.0);
  if (mode_num != 0.0 && mode_num != 1.0) {
    std::ostringstream os;
    os << "<numeric name=\"quadsim_mode\">: unknown mode " << mode_num << " (0 = ideal, 1 = bldc)";
    fail(os.str());
  }
  af.mode = mode_num == 1.0 ? ActuationMode::kBldc : ActuationMode::kIdeal;
  if (mode_overridden_) af.mode = mode_override_;
  auto positive = [&fail](const char* numeric, double v, bool allow_zero) {
    if (!std::isfinite(v) || v < 0.0 || (!allow_zero && v == 0.0)) {
      std::ostringstream os;
      os << "<numeric name=\"" << numeric << "\"> must be " << (allow_zero ? ">= 0" : "> 0")
         << " (got " << v << ")";
      fail(os.str());
    }
  };
  positive("quadsim_k_t", af.k_t, false);
  positive("quadsim_k_d", af.k_d, false);
  positive("quadsim_j_r", af.j_r, true);
  positive("quadsim_omega_max", af.omega_max, false);
  positive("quadsim_motor_d", af.motor.d, false);
  positive("quadsim_v_max", af.motor.v_max, true);
  if (m->opt.gravity[0] != 0 || m->opt.gravity[1] != 0 || !(m->opt.gravity[2] < 0)) {
    fail("<option gravity> must point along -z (\"0 0 -g\")");
  }
  af.gravity = -m->opt.gravity[2];
  return af;
}

void QuadModel::ReadComposite(Airframe* out) {
  mjModel* m = m_;
  const std::string& f = name_;
  auto fail = [&f](const std::string& what) { throw ModelError(f + ": " + what); };
  Airframe& af = *out;
  // --- mass, COM and inertia of the quadrotor subtree at qpos0 with the body at the origin
  mjData* d = mj_makeData(m);
  mju_copy(d->qpos, m->qpos0, m->nq);
  for (int k = 0; k < 3; ++k) d->qpos[qpos_adr_ + k] = 0.0;
  d->qpos[qpos_adr_ + 3] = 1.0;
  for (int k = 4; k < 7; ++k) d->qpos[qpos_adr_ + k] = 0.0;
  mj_kinematics(m, d);
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> r_wb(d->xmat + 9 * body_id_);
  const Eigen::Vector3d p_wb(d->xpos + 3 * body_id_);
  double mass = 0.0;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
  for (int b = 0; b < m->nbody; ++b) {
    if (!InSubtree(m, b, body_id_)) continue;
    mass += m->body_mass[b];
    first_moment += m->body_mass[b] * (r_wb.transpose() * (Eigen::Vector3d(d->xipos + 3 * b) - p_wb));
  }
  if (!(m->body_mass[body_id_] > 0.0) || !(mass > 0.0)) {
    mj_deleteData(d);
    std::ostringstream os;
    os << "<body name=\"quadrotor\"> mass must be > 0 (got " << m->body_mass[body_id_] << ")";
    fail(os.str());
  }
  com_B_ = first_moment / mass;
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  for (int b = 0; b < m->nbody; ++b) {
    if (!InSubtree(m, b, body_id_)) continue;
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> r_wi(d->ximat + 9 * b);
    const Eigen::Matrix3d r_bi = r_wb.transpose() * r_wi;
    const Eigen::Vector3d diag(m->body_inertia + 3 * b);
    const Eigen::Vector3d r =
        r_wb.transpose() * (Eigen::Vector3d(d->xipos + 3 * b) - p_wb) - com_B_;
    inertia += r_bi * diag.asDiagonal() * r_bi.transpose() +
               m->body_mass[b] * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
  std::array<Eigen::Vector3d, 4> site_p;
  std::array<Eigen::Vector3d, 4> site_z;
  for (int i = 0; i < 4; ++i) {
    const int s = site_ids_[i];
    site_p[i] = r_wb.transpose() * (Eigen::Vector3d(d->site_xpos + 3 * s) - p_wb) - com_B_;
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> r_ws(d->site_xmat + 9 * s);
    site_z[i] = r_wb.transpose() * r_ws.col(2);
  }
  mj_deleteData(d);

  const double max_diag = inertia.diagonal().maxCoeff();
  const double max_off = std::max({std::abs(inertia(0, 1)), std::abs(inertia(0, 2)),
                                   std::abs(inertia(1, 2))});
  if (max_off > 1e-6 * max_diag) {
    std::ostringstream os;
    os << "<body name=\"quadrotor\">: the composite inertia about the COM is not diagonal in the "
          "body frame (products of inertia up to "
       << max_off << " kg m^2 vs diagonal " << inertia.diagonal().transpose()
       << "); align the payload with the body axes";
    fail(os.str());
  }
  af.mass = mass;
  af.inertia = inertia.diagonal();
  double arm_sum = 0.0;
  for (int i = 0; i < 4; ++i) {
    if ((site_z[i] - Eigen::Vector3d::UnitZ()).norm() > 1e-9) {
      fail(std::string("<site name=\"") + kRotorNames[i] +
           "\">: its z axis must be the body z axis (thrust direction)");
    }
    af.rotors[i].p_B = site_p[i];
    af.rotors[i].yaw_sign = yaw_sign_[i];
    arm_sum += site_p[i].head<2>().norm();
  }
  bool arm_given = false;
  const double arm_num = Numeric(m, "quadsim_arm_length", 0.0, &arm_given);
  af.arm_length = arm_sum / 4.0;
  if (arm_given) {
    // 0.2 % of the arm (1 mm on the thesis's 0.5 m): relative, so the same rounding of the
    // site positions is accepted on a vehicle of any size.
    if (std::abs(arm_num - af.arm_length) > 2e-3 * af.arm_length) {
      std::ostringstream os;
      os << "<numeric name=\"quadsim_arm_length\"> = " << arm_num
         << " m disagrees with the rotor sites (mean distance from the COM axis "
         << af.arm_length << " m; they must agree to 0.2 %)";
      fail(os.str());
    }
    af.arm_length = arm_num;
  }
}

void QuadModel::WriteParameters() {
  mjModel* m = m_;
  const Airframe& af = airframe_;
  // --- write the callbacks' parameters into the rotor actuators
  const bool bldc = af.mode == ActuationMode::kBldc;
  const double v_max = af.VMax();
  for (int i = 0; i < 4; ++i) {
    const int a = actuator_ids_[i];
    mjtNum* dyn = m->actuator_dynprm + a * mjNDYN;
    mjtNum* gain = m->actuator_gainprm + a * mjNGAIN;
    mjtNum* bias = m->actuator_biasprm + a * mjNBIAS;
    std::fill(dyn, dyn + mjNDYN, 0.0);
    std::fill(gain, gain + mjNGAIN, 0.0);
    std::fill(bias, bias + mjNBIAS, 0.0);
    dyn[kDynA0] = af.motor.a0;
    dyn[kDynA1] = af.motor.a1;
    dyn[kDynA2] = af.motor.a2;
    dyn[kDynD] = af.motor.d;
    dyn[kDynVMax] = v_max;
    dyn[kDynOmegaMax] = af.omega_max;
    dyn[kDynMode] = bldc ? 1.0 : 0.0;
    dyn[kSlotMagic] = kMagic;
    gain[kGainIndex] = i;
    gain[kGainBody] = body_id_;
    gain[kGainDof] = qvel_adr_ + 3;
    gain[kGainJr] = af.j_r;
    for (int k = 0; k < 4; ++k) gain[kGainAct0 + k] = actuator_ids_[k];
    gain[kGainYawSign] = yaw_sign_[i];
    gain[kSlotMagic] = kMagic;
    bias[kBiasKt] = af.k_t;
    bias[kBiasMode] = bldc ? 1.0 : 0.0;
    bias[kSlotMagic] = kMagic;
    m->actuator_gear[6 * a + 5] = yaw_sign_[i] * af.k_d / af.k_t;
    // ideal: s_i may be negative and is not clipped; bldc: V in [0, V_max], Omega in [0, max]
    m->actuator_ctrllimited[a] = bldc ? 1 : 0;
    m->actuator_ctrlrange[2 * a] = 0.0;
    m->actuator_ctrlrange[2 * a + 1] = bldc ? v_max : 0.0;
    m->actuator_forcelimited[a] = 0;
    m->actuator_actlimited[a] = bldc ? 1 : 0;
    m->actuator_actrange[2 * a] = 0.0;
    m->actuator_actrange[2 * a + 1] = bldc ? af.omega_max : 0.0;
  }
  const int mode_id = mj_name2id(m, mjOBJ_NUMERIC, "quadsim_mode");
  if (mode_id >= 0 && m->numeric_size[mode_id] >= 1) {
    m->numeric_data[m->numeric_adr[mode_id]] = bldc ? 1.0 : 0.0;
  }
}

void SetInitialState(const QuadModel& quad, const State& x, const Eigen::Vector4d& omega,
                     mjData* d) {
  const Eigen::Matrix3d r = RotationFromEuler(x.euler);
  const Eigen::Quaterniond q(r);
  const Eigen::Vector3d& c = quad.com_B();
  const Eigen::Vector3d p_origin = x.p_W - r * c;
  const Eigen::Vector3d v_origin = x.v_W - r * x.w_B.cross(c);
  mjtNum* qpos = d->qpos + quad.qpos_adr();
  mjtNum* qvel = d->qvel + quad.qvel_adr();
  for (int k = 0; k < 3; ++k) {
    qpos[k] = p_origin[k];
    qvel[k] = v_origin[k];
    qvel[3 + k] = x.w_B[k];
  }
  qpos[3] = q.w();
  qpos[4] = q.x();
  qpos[5] = q.y();
  qpos[6] = q.z();
  const Airframe& af = quad.airframe();
  for (int i = 0; i < 4; ++i) {
    const int a = quad.actuator_ids()[i];
    d->act[quad.act_adr()[i]] = omega[i];
    d->ctrl[a] = af.mode == ActuationMode::kBldc ? af.motor.SteadyVoltage(omega[i])
                                                 : omega[i] * omega[i];
  }
}

State ReadState(const QuadModel& quad, const mjData* d) {
  const mjtNum* qpos = d->qpos + quad.qpos_adr();
  const mjtNum* qvel = d->qvel + quad.qvel_adr();
  const Eigen::Matrix3d r =
      Eigen::Quaterniond(qpos[3], qpos[4], qpos[5], qpos[6]).normalized().toRotationMatrix();
  State s;
  s.w_B = Eigen::Vector3d(qvel[3], qvel[4], qvel[5]);
  const Eigen::Vector3d& c = quad.com_B();
  s.p_W = Eigen::Vector3d(qpos[0], qpos[1], qpos[2]) + r * c;
  s.v_W = Eigen::Vector3d(qvel[0], qvel[1], qvel[2]) + r * s.w_B.cross(c);
  s.euler = EulerFromRotation(r);
  return s;
}

Eigen::Vector4d ReadRotorSpeeds(const QuadModel& quad, const mjData* d) {
  // called at every integrator stage: one branch on the mode, the context read inline
  Eigen::Vector4d w;
  if (quad.airframe().mode == ActuationMode::kBldc) {
    for (int i = 0; i < 4; ++i) w[i] = d->act[quad.act_adr()[i]];
  } else {
    for (int i = 0; i < 4; ++i) {
      const double s = d->ctrl[quad.actuator_ids()[i]];
      w[i] = s > 0.0 ? std::sqrt(s) : 0.0;
    }
  }
  // dead rotors do not turn (the run's faults, through the context; d->time is the stage's)
  if (quad.model()->nuserdata >= 1) {
    const RunContext* ctx = GetContext(d);
    if (ctx != nullptr && ctx->faults != nullptr && !ctx->faults->empty()) {
      w = ctx->faults->Speeds(d->time, w);
    }
  }
  return w;
}

void WriteCommand(const QuadModel& quad, const ActuatorCommand& cmd, mjData* d) {
  for (int i = 0; i < 4; ++i) d->ctrl[quad.actuator_ids()[i]] = cmd.u[i];
}

}  // namespace quadsim
