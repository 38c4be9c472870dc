#pragma once
// One synthesised step on flat or sloped ground (method §4.3, A9 + A12 wired on the
// reference step of gait_analysis): from the reference step and the terrain height
// change h_t, per-frame DHM DOFs whose hip and knee angles come from the analytic leg
// IK (leg_ik.hpp), the pelvis on f'_P(phi) and the swing ankle on f''_A(phi) = f'_A(phi)
// (no stairs: A11 does not apply).
//
// Per frame i (phase phi_i of the reference step):
//   1. A9: f'_P, f'_A = adapt_to_terrain(f_P, f_A_DB, h_t) in the step frame;
//   2. DOFs start as the reference's; the pelvis height moves by z'_P - z_P;
//   3. pelvis frame and hip centres from dhm_pose of those DOFs;
//   4. A12: hip internal rotation copied from the reference; hip flexion, adduction
//      and knee flexion by solve_leg_ik, the stance leg to the reference stance ankle
//      (the foot stays planted at its footprint), the swing leg to f''_A;
//   5. ROM: the DHM table's limits for those DOFs.
//   6. heel rise about the stance toe where the stance leg falls short (option).
// Not yet wired (see docs/gait_synthesis.md): strides other than the reference's
// (A8 CCD F_t + stance splines), the swing foot's A10 elevation angles, the stance foot
// lying on the slope's plane P, A11 on stairs, turning (theta_hip^inter growing to theta_rot).
#include <cstdint>
#include <vector>

#include "asiswalk/body/dhm.hpp"
#include "asiswalk/gait/gait_analysis.hpp"
#include "asiswalk/gait/leg_ik.hpp"

namespace asiswalk::gait {

struct SynthStepOptions {
  double terrain_height = 0.0;  // h_t, metres the swing foot lands above the stance heel
                                // (a slope of angle a: step length * tan(a)); |h_t| <= 0.5
  // A9 reading (terrain_adaptation.hpp): false keeps the reference's own vertical
  // motion in time, so that h_t = 0 reproduces the reference; true = Eqs. 2-3 as printed.
  bool remap_reference_height = false;
  double ik_tolerance = 1e-6;   // metres, ankle error up to which a frame counts as reached
  // A12 heel-to-toe contact where the stance leg cannot reach its planted ankle (late
  // stance on an upward slope): the stance foot turns about its toe joint (p_c = toe)
  // about the step's lateral axis, just enough (bisection, up to max_heel_rise_deg) for
  // the leg to reach, and the ankle dorsiflexion follows from the foot's new elevation
  // angle (ankle_dorsiflexion_for_elevation). Never triggers when the leg reaches.
  bool heel_rise = true;
  // The stance foot keeps the reference's elevation angle (turned by the heel rise): its
  // ankle dorsiflexion follows the new shank pitch, so the planted foot does not tilt.
  bool keep_stance_elevation = true;
  double max_heel_rise_deg = 60.0;  // degrees, (0, 90]
};

struct SynthStepResult {
  std::vector<double> dofs;          // N x 41 (metres, degrees), world
  std::vector<double> pelvis;        // N x 3, f'_P in the world, metres
  std::vector<double> swing_ankle;   // N x 3, f''_A target in the world
  std::vector<double> stance_ankle;  // N x 3, stance ankle target in the world
  std::vector<std::uint8_t> reached; // N x 2 (stance, swing): IK reached its target
  std::size_t unreached_frames = 0;  // frames where either leg missed its target
  std::size_t clamped_frames = 0;    // frames where a ROM limit clamped a leg joint
  std::size_t heel_rise_frames = 0;  // frames where the stance foot turned about its toe
  double max_ankle_error = 0.0;      // metres, over both legs and all frames
};

// phases: the analysis' phase grid (GaitAnalysisResult::phases). Throws ParameterError
// on a step whose arrays do not match the grid or an implausible h_t.
SynthStepResult synthesise_step(const body::Dhm& dhm, const GaitStep& reference,
                                const std::vector<double>& phases,
                                const SynthStepOptions& options = {});

}  // namespace asiswalk::gait
