// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph tests: constructed shapes for the GeoTopo error classes of issue 15 (turn pre-test,
// single part against a reflection pair, stabilizers and pedals). Part names are the labels
// ("tail.fin.left"), so a test reads the answer by name. Shapes are z-up, metres, exact (no
// noise), built in code, independent of the benchmark generator (core/synthetic) and its seeds.
#pragma once

#include "core/graph/structure_graph.h"

namespace topomorph::testing {

/// A table: a 1.2 × 0.8 m top at 0.75 m (front edge at y = −0.4) and four legs, the front pair set
/// `front_inset` metres in from the front edge, the back pair `back_inset` in from the back edge.
/// With different insets the two halves differ only in where the legs stand, so a silhouette or a
/// chamfer test cannot tell front from back; the table is not turned (front is −y).
[[nodiscard]] StructureGraph inset_leg_table(double front_inset, double back_inset);

/// Tails of constructed_airplane().
enum class AirplaneTail {
  Fin,                ///< one upright fin on the mirror plane ("tail.fin")
  VTail,              ///< two fins tilted from the horizontal ("tail.fin.{left,right}")
  FinAndStabilizers,  ///< an upright fin and a horizontal stabilizer pair at its root ("tail.stabilizer.{left,right}")
  TTail,              ///< an upright fin and the stabilizer pair on its top
};

/// An airplane: a 10 m fuselage along x (nose +x) 1 m above the ground, a main wing pair
/// ("wing.main.{left,right}", left +y) at mid length, and the tail at the rear; a V-tail's fins rise
/// `vee_degrees` from the horizontal.
[[nodiscard]] StructureGraph constructed_airplane(AirplaneTail tail, double vee_degrees = 40.0);

/// A velocipede, forward +x: front wheel (rim loop and hub, "wheel.front.*") in a fork
/// ("fork.{left,right}") under a head tube, a main tube from the head tube to the rear, a seat tube
/// with saddle ("seat.saddle") and a crank pair with pedals ("crank.*", "pedal.{left,right}") at
/// its foot. Bicycle: one rear wheel ("wheel.rear.{rim,hub}") held by chain stays
/// ("frame.stay.chain.{left,right}"). Tricycle: two rear wheels ("wheel.rear.{left,right}.{rim,hub}")
/// on an axle ("frame.axle") that the main tube meets in its middle; smaller wheels.
[[nodiscard]] StructureGraph constructed_velocipede(bool tricycle);

/// A constructed_velocipede bicycle whose tall part is at one end: the saddle 1.1 m above the
/// cranks and the handlebar on the head tube, or (tall_handlebar) the saddle 0.3 m above the
/// cranks and the handlebar on a 0.5 m stem ("handlebar.stem"). Neither is turned (forward +x); the
/// two have the highest point at opposite ends.
[[nodiscard]] StructureGraph tall_end_bicycle(bool tall_handlebar);

}  // namespace topomorph::testing
