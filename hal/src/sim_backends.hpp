#pragma once
// The `sim` backend family: DDS clients of the simulator component's device topics
// (lineup::topics::kSim*), so that the drivers work with the simulator in another process or
// host. Each backend makes its endpoints on the driver component's Context; their callbacks run
// on that component's executor, so nothing here needs locks or blocks.

#include "lineup/hal/registry.hpp"

namespace lineup::hal::sim {

void register_backends(Registry<MobileBase>& r);
void register_backends(Registry<RangeRing>& r);
void register_backends(Registry<LaserStripe>& r);
void register_backends(Registry<Bumpers>& r);
void register_backends(Registry<PanTilt>& r);
void register_backends(Registry<Speech>& r);
void register_backends(Registry<CupDetector>& r);
void register_backends(Registry<StereoCamera>& r);  // sim_camera.cpp
void register_backends(Registry<Camera>& r);        // sim_camera.cpp: the cup-holder camera

}  // namespace lineup::hal::sim
