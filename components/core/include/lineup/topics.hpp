#pragma once
// The project's topics: name, IDL type and QoS preset, bound once. Components make their
// publishers and subscriptions from these specs only (remaps rename them per instance).
// Each component's header lists which of these it uses, with rates and units.

#include <lineup/msg/base.hpp>
#include <lineup/msg/camera.hpp>
#include <lineup/msg/common.hpp>
#include <lineup/msg/cup.hpp>
#include <lineup/msg/errand.hpp>
#include <lineup/msg/head.hpp>
#include <lineup/msg/line.hpp>
#include <lineup/msg/nav.hpp>
#include <lineup/msg/people.hpp>
#include <lineup/msg/range.hpp>
#include <lineup/msg/sim.hpp>
#include <lineup/msg/speech.hpp>
#include <lineup/msg/system.hpp>

#include "lineup/core/topic.hpp"

namespace lineup::topics {

// Framework
inline constexpr Topic<msg::Heartbeat> kHeartbeat{"lineup/heartbeat", QosPreset::kState};
inline constexpr Topic<msg::Clock> kClock{"lineup/clock", QosPreset::kState};

// Base driver (components/base_driver, docs/components/base_driver.md)
inline constexpr Topic<msg::VelocityCommand> kBaseCmdVel{"base/cmd_vel", QosPreset::kCommand};
// A VelocityCommand with v = omega = 0 on this topic clears a latched bump stop.
inline constexpr Topic<msg::VelocityCommand> kBaseClearBump{"base/clear_bump", QosPreset::kEvent};
inline constexpr Topic<msg::Odometry> kBaseOdom{"base/odom", QosPreset::kSensor};
inline constexpr Topic<msg::SonarRing> kBaseSonar{"base/sonar", QosPreset::kSensor};
inline constexpr Topic<msg::LaserStripeScan> kBaseLaser{"base/laser", QosPreset::kSensor};
inline constexpr Topic<msg::BumpPanels> kBaseBumpers{"base/bumpers", QosPreset::kSensor};
inline constexpr Topic<msg::BaseState> kBaseState{"base/state", QosPreset::kState};

// Head driver (components/head_driver)
inline constexpr Topic<msg::PanTiltCommand> kHeadCmd{"head/cmd", QosPreset::kCommand};
inline constexpr Topic<msg::PanTiltState> kHeadState{"head/state", QosPreset::kState};

// Speech (components/speech)
inline constexpr Topic<msg::SpeechRequest> kSpeechRequest{"speech/request", QosPreset::kEvent};
inline constexpr Topic<msg::SpeechStatus> kSpeechStatus{"speech/status", QosPreset::kEvent};

// Stereo camera (components/stereo_camera, docs/components/stereo_camera.md): the rectified
// pair with calibration, the people detector's input. Plain: published with Publisher::loan().
inline constexpr Topic<msg::StereoFrame> kCameraStereo{"camera/stereo", QosPreset::kSensor};
// Who needs pairs, how often (the driver's on_demand mode): stand_in_line while it looks and
// waits in line, the navigator (personal-space costs) while it drives.
inline constexpr Topic<msg::CameraDemand> kCameraStereoDemand{"camera/stereo/demand", QosPreset::kEvent};

// Cup holder: the camera's images (components/cup_camera) and what cup_detector makes of them.
inline constexpr Topic<msg::MonoImage> kCupImage{"cup/image", QosPreset::kSensor};
// What the cup camera's consumers ask of it when it streams on demand (the errand, while it
// needs to know about the cup).
inline constexpr Topic<msg::CameraDemand> kCameraCupDemand{"camera/cup/demand", QosPreset::kEvent};
inline constexpr Topic<msg::CupState> kCupState{"cup/state", QosPreset::kState};

// People detection (components/people_detector): everyone in view, in the robot frame ("base").
inline constexpr Topic<msg::People> kPeople{"people/detections", QosPreset::kSensor};

// Drive arbitration (components/drive_mux): only the selected source's commands reach
// base/cmd_vel; VELOCITY_SOURCE_SAFETY on any input always wins. The errand selects.
inline constexpr Topic<msg::DriveSelect> kDriveSelect{"drive/select", QosPreset::kState};
inline constexpr Topic<msg::VelocityCommand> kTeleopCmdVel{"teleop/cmd_vel", QosPreset::kCommand};
inline constexpr Topic<msg::VelocityCommand> kSafetyCmdVel{"safety/cmd_vel", QosPreset::kCommand};

// Localisation and navigation (components/localizer, components/navigator).
inline constexpr Topic<msg::PoseEstimate> kNavPose{"nav/pose", QosPreset::kState};
// An initial pose for the localiser (re-initialises the filter around it).
inline constexpr Topic<msg::PoseEstimate> kNavInitialPose{"nav/initial_pose", QosPreset::kEvent};
inline constexpr Topic<msg::NavGoal> kNavGoal{"nav/goal", QosPreset::kEvent};
inline constexpr Topic<msg::NavStatus> kNavStatus{"nav/status", QosPreset::kState};
inline constexpr Topic<msg::VelocityCommand> kNavCmdVel{"nav/cmd_vel", QosPreset::kCommand};

// Standing in line (components/stand_in_line).
inline constexpr Topic<msg::LineTask> kLineTask{"line/task", QosPreset::kEvent};
inline constexpr Topic<msg::LineStatus> kLineStatus{"line/status", QosPreset::kState};
inline constexpr Topic<msg::LineEstimate> kLineEstimate{"line/estimate", QosPreset::kState};
inline constexpr Topic<msg::VelocityCommand> kLineCmdVel{"line/cmd_vel", QosPreset::kCommand};

// The coffee errand (components/errand; `lineup order coffee`, `lineup errand status`).
inline constexpr Topic<msg::ErrandOrder> kErrandOrder{"errand/order", QosPreset::kEvent};
inline constexpr Topic<msg::ErrandStatus> kErrandStatus{"errand/status", QosPreset::kState};

// The simulator's devices (components/simulator). Only the HAL's `sim` backends use these;
// behaviour components use the driver topics above.
inline constexpr Topic<msg::VelocityCommand> kSimBaseCmd{"sim/base/cmd", QosPreset::kCommand};
inline constexpr Topic<msg::Odometry> kSimBaseOdom{"sim/base/odom", QosPreset::kSensor};
inline constexpr Topic<msg::BaseState> kSimBaseState{"sim/base/state", QosPreset::kState};
inline constexpr Topic<msg::SonarRing> kSimBaseSonar{"sim/base/sonar", QosPreset::kSensor};
inline constexpr Topic<msg::LaserStripeScan> kSimBaseLaser{"sim/base/laser", QosPreset::kSensor};
inline constexpr Topic<msg::BumpPanels> kSimBaseBumpers{"sim/base/bumpers", QosPreset::kSensor};
inline constexpr Topic<msg::PanTiltState> kSimHeadState{"sim/head/state", QosPreset::kState};
inline constexpr Topic<msg::SpeechRequest> kSimSpeechHeard{"sim/speech/heard", QosPreset::kEvent};
inline constexpr Topic<msg::CupState> kSimCupState{"sim/cup/state", QosPreset::kState};
// The rendered cup-holder camera image (the sim backend of the cup camera).
inline constexpr Topic<msg::MonoImage> kSimCupImage{"sim/cup/image", QosPreset::kSensor};
// The rendered stereo pair (both images, one stamp = the simulated time they show).
inline constexpr Topic<msg::StereoFrame> kSimCameraStereo{"sim/camera/stereo", QosPreset::kSensor};
// The rate the sim backend of the stereo driver wants rendered (0 = none; absent: camera_rate_hz).
inline constexpr Topic<msg::CameraDemand> kSimCameraStereoRate{"sim/camera/stereo/rate", QosPreset::kState};
// The cup camera's sim backend asks the simulator for this many cup-holder images per second.
inline constexpr Topic<msg::CameraDemand> kSimCupCameraRate{"sim/cup/rate", QosPreset::kState};
// Ground truth: for evaluation and tools ONLY. No behaviour component may subscribe to it.
inline constexpr Topic<msg::GroundTruth> kSimGroundTruth{"sim/ground_truth", QosPreset::kSensor};

// Requests to cup_detector (components/cup_detector): CUP_ACTION_TAKE_REFERENCE when the holder
// is known to be empty (the errand sends it before ordering).
inline constexpr Topic<msg::CupCommand> kCupCommand{"cup/command", QosPreset::kEvent};

}  // namespace lineup::topics

namespace lineup::topics {
// Localisation (components/localizer): the map -> odometry correction of the last filter update
// (pose = X_MO, frame "map"; covariance, confidence and localized as in nav/pose), so that a
// consumer can turn base/odom into map poses itself: X_MB = X_MO * X_OB.
inline constexpr Topic<msg::PoseEstimate> kNavMapOdom{"nav/map_odom", QosPreset::kState};
}  // namespace lineup::topics
