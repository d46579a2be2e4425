// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/workspace/device_workspace.h"

#include "exofit/kinematics/parameter_derivation.h"

namespace exofit::workspace {

Result<DeviceWorkspace> computeDeviceWorkspace(const kinematics::ExoskeletonModel& model,
                                               const DeviceWorkspaceOptions& o) {
  Result<AnalyticalWorkspace> sweep = computeAnalyticalWorkspace(model, o.sweep);
  if (!sweep) return std::unexpected(sweep.error());
  Result<WorkspaceSolid> solid = prepareWorkspace(sweep->cloud.points, o.fit);
  if (!solid)
    return std::unexpected(withContext(
        solid.error(), std::string(kinematics::variantName(model.variant())) + " workspace"));
  DeviceWorkspace w;
  w.variant = model.variant();
  w.sweep = std::move(*sweep);
  w.solid = std::move(*solid);
  return w;
}

Result<DeviceWorkspace> computeDeviceWorkspace(const SubjectParameters& params,
                                               const DeviceConfig& device,
                                               kinematics::Variant variant,
                                               const DeviceWorkspaceOptions& o) {
  if (Status s = validateDeviceConfig(device); !s) return std::unexpected(s.error());
  // The device's ranges in chain angles, as computeSubjectParameters derives them (spec §3.1):
  // γ1 measured from the rest clavicle angle, the no-clavicle lock at rest or at zero.
  SubjectParameters p = params;
  p.device = device;
  p.jointRanges = device.jointRanges;
  p.jointRanges[0].minRad += params.restAnglesRad[0];
  p.jointRanges[0].maxRad += params.restAnglesRad[0];
  p.noClavicleAngleRad =
      device.noClavicleLock == ClavicleLock::AtRestAngle ? params.restAnglesRad[0] : 0.0;
  Result<kinematics::ExoskeletonModel> model = kinematics::modelFromParameters(p, variant);
  if (!model) return std::unexpected(model.error());
  return computeDeviceWorkspace(*model, o);
}

Result<WorkspaceSolid> computeHumanWorkspace(const Vertices& humanCloud, const FitOptions& o) {
  Result<WorkspaceSolid> solid = prepareWorkspace(humanCloud, o);
  if (!solid) return std::unexpected(withContext(solid.error(), "human workspace"));
  return solid;
}

Result<WorkspaceFit> fitDeviceWorkspace(const DeviceWorkspace& device, const WorkspaceSolid& human,
                                        const FitOptions& o) {
  return fitWorkspaces(human, device.solid, o);
}

Result<DeviceFitResult> computeDeviceFit(const SubjectParameters& params,
                                         const DeviceConfig& device, kinematics::Variant variant,
                                         const Vertices& humanCloud,
                                         const DeviceWorkspaceOptions& o) {
  Result<WorkspaceSolid> human = computeHumanWorkspace(humanCloud, o.fit);
  if (!human) return std::unexpected(human.error());
  Result<DeviceWorkspace> m = computeDeviceWorkspace(params, device, variant, o);
  if (!m) return std::unexpected(m.error());
  Result<WorkspaceFit> fit = fitDeviceWorkspace(*m, *human, o.fit);
  if (!fit) return std::unexpected(fit.error());
  return DeviceFitResult{std::move(*m), std::move(*human), std::move(*fit)};
}

}  // namespace exofit::workspace
