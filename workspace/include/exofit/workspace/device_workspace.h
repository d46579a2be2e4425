// SPDX-License-Identifier: GPL-3.0-or-later
// One call per question a design pipeline asks ([PM18] §4–5): what workspace does this device
// give this subject (sweep → cloud → concave hull → solid), and how well does it fit the
// subject's own workspace (|R ∩ M|, P(k)). Composes analytical_workspace.h, concave_hull.h
// and fitting_index.h; lengths mm, volumes mm³, angles radians.
#pragma once

#include "exofit/core/device_config.h"
#include "exofit/core/error.h"
#include "exofit/core/mesh.h"
#include "exofit/core/subject_parameters.h"
#include "exofit/kinematics/exoskeleton_model.h"
#include "exofit/workspace/analytical_workspace.h"
#include "exofit/workspace/fitting_index.h"

namespace exofit::workspace {

// How a device workspace is sampled and measured.
struct DeviceWorkspaceOptions {
  // Sampling of the joint ranges. Sobol by default: a grid's lattice of cospherical points
  // gives Delaunay slivers whose circumradii (up to ~10¹³ mm) defeat the automatic R
  // (docs/workspace.md); with a grid, give fit.hull.alphaRadiusMm.
  SweepOptions sweep = {.sampling = SweepSampling::QuasiRandom, .samples = 200000};
  FitOptions fit = {};  // hull method and R, solid surface, wrap, column check
};

// A device's workspace, ready to be reported and intersected.
struct DeviceWorkspace {
  kinematics::Variant variant = kinematics::Variant::CoronalClavicle;
  AnalyticalWorkspace sweep;  // the cloud (base frame, mm) and how it was sampled
  WorkspaceSolid solid;       // its concave hull (volume, R, surface) and intersectable solid
  double volumeMm3() const { return solid.volumeMm3(); }  // |M|, mm³
};

// The workspace of `model` (its variant, dimensions and ranges). Errors: as
// computeAnalyticalWorkspace and prepareWorkspace.
Result<DeviceWorkspace> computeDeviceWorkspace(const kinematics::ExoskeletonModel& model,
                                               const DeviceWorkspaceOptions& options = {});

// The workspace of one subject's device in `variant`: the chain lengths of `params`, the joint
// ranges and no-clavicle lock of `device` (γ1's range taken from the subject's rest clavicle
// angle, as computeSubjectParameters does; pass params.device for the derived device). The
// other device fields do not move the tracked point (spec §3) and are not read. Errors:
// InvalidParameters (validateDeviceConfig, the model), then as the overload above.
Result<DeviceWorkspace> computeDeviceWorkspace(const SubjectParameters& params,
                                               const DeviceConfig& device,
                                               kinematics::Variant variant,
                                               const DeviceWorkspaceOptions& options = {});

// The user's workspace R from a cloud (e.g. the anatomical cloud of a mocap trial, in the
// same base frame, mm). Errors: as prepareWorkspace.
Result<WorkspaceSolid> computeHumanWorkspace(const Vertices& humanCloud,
                                             const FitOptions& options = {});

// |R ∩ M| (exact corefinement, checked by columns) and P(k) of a device against a user.
// `options.columns` sets the check's resolution. Errors: as fitWorkspaces.
Result<WorkspaceFit> fitDeviceWorkspace(const DeviceWorkspace& device, const WorkspaceSolid& human,
                                        const FitOptions& options = {});

// Everything at once: sweep the device, hull both clouds, intersect.
struct DeviceFitResult {
  DeviceWorkspace device;  // M
  WorkspaceSolid human;    // R
  WorkspaceFit fit;        // |R ∩ M|, P(0), P(1), P(k) via fit.index.at(k)
};

// computeDeviceWorkspace(params, device, variant) + computeHumanWorkspace(humanCloud) +
// fitDeviceWorkspace, with options.fit for both hulls. Errors: as those (the human cloud's
// errors carry the context "human workspace").
Result<DeviceFitResult> computeDeviceFit(const SubjectParameters& params,
                                         const DeviceConfig& device, kinematics::Variant variant,
                                         const Vertices& humanCloud,
                                         const DeviceWorkspaceOptions& options = {});

}  // namespace exofit::workspace
