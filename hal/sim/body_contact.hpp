// The robot's body, a circle, against the scene: how far a move can go before it touches
// something, and which bumper arcs are in contact (docs/worlds.md).
#pragma once

#include <cstdint>

#include "hal/sim/scene.hpp"

namespace magellan::hal::sim {

// Fraction in [0, 1] of the straight move from centre by `move` that a circle of `radius`
// can make before it touches a segment or a person; the stop is a micrometre short of the
// contact so the body never overlaps. A body already touching (or overlapping, after being
// set down or a door closing on it) may move away or along, not further in; nor at all
// while the wheels push into what it touches (push: unit direction the wheels drive in, or
// zero), since stalled wheels do not let slip creep it along the obstacle.
double free_fraction(const Scene& scene, Vec2 centre, Vec2 move, double radius, Vec2 push);

// Bumper bits of a ring of `segments` equal arcs around a circle of `radius`: arc 0 is
// centred on `heading` (the steering direction), arcs count counter-clockwise. A bit is set
// for every obstacle closer to the body than tolerance, by the bearing of the nearest point
// of the obstacle; a contact within a quarter degree of an arc boundary sets both arcs.
std::uint32_t bumper_bits(const Scene& scene, Vec2 centre, double radius, double heading,
                          int segments, double tolerance);

}  // namespace magellan::hal::sim
