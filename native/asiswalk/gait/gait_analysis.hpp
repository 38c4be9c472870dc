#pragma once
// Gait-cycle analysis of a reference clip on the DHM (method §4.3.2-4.3.4):
// heel strikes and toe offs per foot from foot-point heights and speeds,
// strides, stride length, cadence, speed, double support, and one step over
// the normalised phase phi in [0, 1] with what the synthesis consumes:
// stance-leg angles theta_DB(phi), swing ankle trajectory f_A_DB(phi), pelvis
// trajectory f_P(phi), foot elevation angles theta_E(phi), and the posture at
// initial contact F_i.
//
// A step runs from the heel strike of the stance foot (phi = 0) to the heel
// strike of the other (swing) foot (phi = 1): the stance foot is in mid-stance
// at phi = 0.4-0.6, the swing foot leaves the floor near phi = 0.2 and lands at
// phi = 1, where F_i is taken (§4.3.2: "the initial contact frame of the next
// walking step (phi = 1)").
//
// Positions of a step are in its step frame: origin at the stance heel at
// phi = 0 on the floor (z = 0 after retargeting), Y = the horizontal direction
// the pelvis moves over the step (the paper's walking axis y), Z up, X = Y x Z.
// Elevation angle (§4.3.4, Fig. 11a): the angle between the sole (the vector
// toe tip -> heel) and the vertical axis l_z, degrees: 90 = sole flat, < 90 =
// heel raised (push-off), > 90 = toes raised (heel contact).
//
// No complete step in the clip -> FormatError(FileKind::Motion, source, -1, -1,
// "no detectable gait cycle: ...") (Python: MotionFormatError).
#include <cstdint>
#include <string>
#include <vector>

#include "asiswalk/body/dhm.hpp"

namespace asiswalk::gait {

struct GaitAnalysisOptions {
  double contact_height = 0.04;  // m above the point's lowest level over the clip; (0, 0.2]
  double contact_speed = 0.6;    // m/s, horizontal speed below which a low point is on the floor; (0, 5]
  double min_contact_time = 0.1;  // s, shorter contacts are dropped; [0, 1]
  double min_gap_time = 0.12;     // s, shorter breaks in a contact are filled; [0, 1]
  double min_step_time = 0.25;   // s, steps outside [min, max] are not gait steps
  double max_step_time = 1.5;
  int phase_samples = 101;       // samples of phi over [0, 1]; [3, 10000]
};

struct GaitStep {
  int stance_foot = 0;            // 0 = left, 1 = right (the swing foot is the other)
  double start_frame = 0;         // heel strike of the stance foot (phi = 0)
  double end_frame = 0;           // heel strike of the swing foot (phi = 1)
  double swing_toe_off_phase = 0;  // phi at which the swing foot left the floor
  double duration = 0;            // s
  double length = 0;              // m, heel to heel along Y at phi = 1
  double origin[3] = {0, 0, 0};   // step frame in the world: origin (m)
  double heading = 0;             // and the angle of its Y axis from world +Y, degrees (CCW)
  // phase_samples rows each:
  std::vector<double> dofs;            // x 41, the whole body (world DOFs, for the upper body)
  std::vector<double> stance_angles;   // x 7: hip flexion, adduction, rotation, knee flexion,
  std::vector<double> swing_angles;    //      ankle dorsiflexion, inversion, toe extension (deg)
  std::vector<double> pelvis;          // x 3 f_P(phi), step frame, m
  std::vector<double> swing_ankle;     // x 3 f_A_DB(phi), step frame, m
  std::vector<double> stance_ankle;    // x 3, step frame, m
  std::vector<double> stance_heel;     // x 3, step frame, m
  std::vector<double> swing_heel;      // x 3
  std::vector<double> swing_toe;       // x 3
  std::vector<double> elevation_stance;  // theta_E^st(phi), deg
  std::vector<double> elevation_swing;   // theta_E^sw(phi), deg
  std::vector<double> initial_posture;   // 41 DOFs at phi = 1 (F_i)
};

struct GaitStride {
  int foot = 0;
  std::int64_t start_frame = 0, end_frame = 0;  // consecutive heel strikes of `foot`
  double duration = 0, length = 0;              // s, m (heel to heel, horizontal)
  double double_support = 0;                    // fraction of the stride with both feet down
};

struct GaitAnalysisResult {
  std::int64_t frames = 0;
  double frame_time = 0;
  std::vector<std::uint8_t> contact;          // frames x 2 (left, right): foot on the floor
  std::vector<double> heel, toe;              // frames x 2 x 3 world positions, m
  std::vector<std::int64_t> heel_strikes[2];  // frame indices per foot
  std::vector<std::int64_t> toe_offs[2];
  std::vector<GaitStride> strides;
  std::vector<GaitStep> steps;
  int reference_step = -1;     // the most typical step (nearest the median duration and length)
  // Medians over the strides (robust to start/stop strides); NaN if there is no stride.
  double stride_length = 0;    // m
  double stride_time = 0;      // s
  double cadence = 0;          // steps per minute: 60 / median step time
  double speed = 0;            // m/s, stride length / stride time
  double double_support = 0;   // fraction of the stride
  std::vector<double> phases;  // phase_samples values 0 .. 1
};

// dofs: frames x 41 DOF vectors of the DHM `body` (as retarget() gives them).
GaitAnalysisResult analyse_gait(const body::Dhm& body, const double* dofs, std::int64_t frames,
                                double frame_time, const std::string& source,
                                const GaitAnalysisOptions& options = {});

}  // namespace asiswalk::gait
