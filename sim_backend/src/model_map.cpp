#include "model_map.hpp"

#include <algorithm>
#include <string>

#include "openral_hal/config_error.hpp"

namespace openral::sim::detail
{

namespace
{

[[noreturn]] void fail(const std::filesystem::path & path, const std::string & what)
{
  throw hal::ConfigError("MuJoCo model '" + path.string() + "': " + what);
}

/// The single joint-transmission actuator on joint `jid`.
int actuator_on_joint(const mjModel * m, int jid, const std::string & joint,
                      const std::filesystem::path & path)
{
  int found = -1;
  for (int a = 0; a < m->nu; ++a) {
    if (m->actuator_trntype[a] == mjTRN_JOINT && m->actuator_trnid[2 * a] == jid) {
      if (found >= 0) {
        fail(path, "joint '" + joint + "' is driven by more than one actuator");
      }
      found = a;
    }
  }
  if (found < 0) {
    fail(path, "joint '" + joint + "' has no actuator");
  }
  return found;
}

}  // namespace

ModelMap resolve_model(const mjModel * m, const hal::RobotDescription & description,
                       const MujocoOptions & options, const std::filesystem::path & path)
{
  if (description.joints.size() != hal::kJointCount) {
    fail(path, "robot description 'joints' must list " + std::to_string(hal::kJointCount) +
                   " joints, got " + std::to_string(description.joints.size()));
  }
  ModelMap map;
  map.arm_index_of_dof.assign(static_cast<std::size_t>(m->nv), -1);
  for (int i = 0; i < kBodyJoints; ++i) {
    const hal::JointSpec & spec = description.joints[static_cast<std::size_t>(i)];
    const int jid = mj_name2id(m, mjOBJ_JOINT, spec.name.c_str());
    if (jid < 0) {
      fail(path,
           "no joint '" + spec.name + "' (robot description joints[" + std::to_string(i) + "])");
    }
    const int type = m->jnt_type[jid];
    if (type != mjJNT_SLIDE && type != mjJNT_HINGE) {
      fail(path, "joint '" + spec.name + "' must be a slide or hinge joint");
    }
    if (m->jnt_limited[jid] &&
        (spec.lower < m->jnt_range[2 * jid] || spec.upper > m->jnt_range[2 * jid + 1])) {
      fail(path, "robot description field 'joints[" + std::to_string(i) +
                     "]': expected lower/upper inside the " + "MJCF range [" +
                     std::to_string(m->jnt_range[2 * jid]) + ", " +
                     std::to_string(m->jnt_range[2 * jid + 1]) + "] of joint '" + spec.name + "'");
    }
    map.qpos[static_cast<std::size_t>(i)] = m->jnt_qposadr[jid];
    map.dof[static_cast<std::size_t>(i)] = m->jnt_dofadr[jid];
    map.actuator[static_cast<std::size_t>(i)] = actuator_on_joint(m, jid, spec.name, path);
    if (i >= kBaseJoints) {
      const int k = i - kBaseJoints;
      map.arm_index_of_dof[static_cast<std::size_t>(m->jnt_dofadr[jid])] = k;
      const int a = map.actuator[static_cast<std::size_t>(i)];
      double lo = -1e300;
      double hi = 1e300;
      if (m->actuator_ctrllimited[a]) {
        lo = m->actuator_ctrlrange[2 * a];
        hi = m->actuator_ctrlrange[2 * a + 1];
      }
      if (spec.effort > 0.0) {
        lo = std::max(lo, -spec.effort);
        hi = std::min(hi, spec.effort);
      }
      if (!(lo < hi) || hi > 1e299) {
        fail(path, "arm actuator on '" + spec.name + "' needs a ctrlrange or an effort limit");
      }
      map.torque_lo[static_cast<std::size_t>(k)] = lo;
      map.torque_hi[static_cast<std::size_t>(k)] = hi;
    }
  }

  // Gripper: a fixed tendon named like the wire joint, over the two finger joints.
  const std::string & gripper = description.joints[hal::kJointCount - 1].name;
  const int tid = mj_name2id(m, mjOBJ_TENDON, gripper.c_str());
  if (tid < 0 || m->tendon_num[tid] != 2) {
    fail(path, "no fixed tendon '" + gripper +
                   "' over exactly two finger joints (robot description joints[10])");
  }
  double finger_lo = 0.0;
  double finger_hi = 0.0;
  for (int k = 0; k < 2; ++k) {
    const int w = m->tendon_adr[tid] + k;
    if (m->wrap_type[w] != mjWRAP_JOINT) {
      fail(path, "tendon '" + gripper + "' must be a fixed (joint) tendon");
    }
    const int jid = m->wrap_objid[w];
    const char * jname = mj_id2name(m, mjOBJ_JOINT, jid);
    const std::string finger = jname != nullptr ? jname : "#" + std::to_string(jid);
    if (m->jnt_type[jid] != mjJNT_SLIDE) {
      fail(path, "finger joint '" + finger + "' must be a slide joint");
    }
    finger_lo += m->jnt_limited[jid] ? m->jnt_range[2 * jid] : -1e300;
    finger_hi += m->jnt_limited[jid] ? m->jnt_range[2 * jid + 1] : 1e300;
    const auto kk = static_cast<std::size_t>(k);
    map.finger_qpos[kk] = m->jnt_qposadr[jid];
    map.finger_dof[kk] = m->jnt_dofadr[jid];
    const int a = actuator_on_joint(m, jid, finger, path);
    map.finger_actuator[kk] = a;
    map.finger_ctrl_lo[kk] = m->actuator_ctrllimited[a] ? m->actuator_ctrlrange[2 * a] : -1e300;
    map.finger_ctrl_hi[kk] = m->actuator_ctrllimited[a] ? m->actuator_ctrlrange[2 * a + 1] : 1e300;
  }

  const hal::JointSpec & g = description.joints[hal::kJointCount - 1];
  if (g.lower < finger_lo || g.upper > finger_hi) {
    fail(path,
         "robot description field 'joints[10]': expected lower/upper inside the fingers' summed "
         "MJCF range [" +
             std::to_string(finger_lo) + ", " + std::to_string(finger_hi) + "]");
  }

  map.ee_site = mj_name2id(m, mjOBJ_SITE, options.ee_site.c_str());
  if (map.ee_site < 0) {
    fail(path, "no end-effector site '" + options.ee_site + "'");
  }
  map.mount_body = mj_name2id(m, mjOBJ_BODY, options.arm_mount_body.c_str());
  if (map.mount_body < 0) {
    fail(path, "no arm-mount body '" + options.arm_mount_body + "'");
  }
  if (!options.object_body.empty()) {
    const int bid = mj_name2id(m, mjOBJ_BODY, options.object_body.c_str());
    if (bid >= 0 && m->body_jntnum[bid] == 1 && m->jnt_type[m->body_jntadr[bid]] == mjJNT_FREE) {
      map.object_qpos = m->jnt_qposadr[m->body_jntadr[bid]];
    }
  }
  map.home_key = options.home_key.empty() ? -1 : mj_name2id(m, mjOBJ_KEY, options.home_key.c_str());
  return map;
}

}  // namespace openral::sim::detail
