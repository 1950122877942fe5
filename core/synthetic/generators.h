// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the five procedural benchmark categories (issue 3; thesis §3.6). Each generator is a
// pure function of (options, seed): same seed → identical shape, on every platform. Shapes are
// z-up, in metres, centred on the origin in x and y, standing on z = 0 (airplanes have no landing
// gear: the fuselage axis is at gear height, 1.8 fuselage radii). Front is −y for furniture, +x for
// vehicles (before the optional random turn). Part ids are opaque (p00, p01, ...); the labels carry the
// semantics. \throw InvalidInput for a negative or non-finite options.noise, and otherwise only on a
// generator bug (the tests run hundreds of seeds per category).
#pragma once

#include <cstdint>

#include "core/synthetic/generated_shape.h"

namespace topomorph {

/// Chairs: four legs (straight or splayed, optional box stretchers) / swivel post with 4–5 star
/// feet / two sled runners; back as one panel (between posts or straight off the seat), vertical
/// bars under a top rail, or 2–6 horizontal slats between two posts; armrests absent, on the seat
/// only, or joining seat and back. Labels: seat, leg.{front,back}.{left,right}, leg.post,
/// leg.foot, leg.runner.{left,right}, stretcher.{front,back}, stretcher.side.{left,right},
/// back.post.{left,right}, back.panel, back.rail, back.bar, back.slat, arm.{left,right}.
[[nodiscard]] GeneratedShape generate_chair(const ShapeOptions& options, std::uint64_t seed);

/// Tables: four legs / pedestal with 3–4 feet / crossed legs / two trestle panels; optional aprons
/// and a lower shelf; rectangular, square or round-ish top. Labels: top,
/// leg.{front,back}.{left,right}, leg.pedestal, leg.foot, leg.panel.{left,right},
/// leg.foot.{left,right}, apron.{front,back}, apron.side.{left,right}, stretcher, shelf.
[[nodiscard]] GeneratedShape generate_table(const ShapeOptions& options, std::uint64_t seed);

/// Beds: a base block (frame and mattress as one thick plate), 4 or 6 legs, headboard as a panel or
/// as posts + bars + rail, optional footboard (same styles), optional side rails. Head is +y.
/// Labels: base,
/// leg.{head,middle,foot}.{left,right}, headboard.panel, headboard.post.{left,right},
/// headboard.bar, headboard.rail, footboard.* likewise, rail.side.{left,right}.
[[nodiscard]] GeneratedShape generate_bed(const ShapeOptions& options, std::uint64_t seed);

/// Velocipedes: bicycles (diamond, step-through or single-beam frame) and tricycles (one front,
/// two rear wheels on an axle; pedals on the front hub or a chain drive); wheels are a rim, a hub,
/// and wire spokes or a disc; fork blades, handlebar and stem, saddle and seat post, cranks and
/// pedals. Labels: wheel.front.{rim,hub,spoke,disc}, wheel.rear.{rim,...} (bicycle),
/// wheel.rear.{left,right}.{rim,...} (tricycle), frame.tube.{top,down,seat,head,main},
/// frame.stay.chain.{left,right}, frame.stay.seat.{left,right}, frame.axle, fork.{left,right},
/// handlebar.bar, handlebar.stem, seat.saddle, seat.post, crank.{left,right}, pedal.{left,right}.
[[nodiscard]] GeneratedShape generate_velocipede(const ShapeOptions& options, std::uint64_t seed);

/// Airplanes: fuselage; straight or swept main wings, optionally canards (two pairs); tail of 1
/// (fin), 2 (V-tail) or 3 fins (fin + stabilizers, conventional or T-tail); 0, 2 (under the wings or
/// on the rear fuselage) or 4 engines on pylons. Nose is +x. Labels: fuselage,
/// wing.main.{left,right}, wing.canard.{left,right}, tail.fin, tail.fin.{left,right},
/// tail.stabilizer.{left,right}, engine.{left,right}[.{inner,outer}], pylon.* likewise.
[[nodiscard]] GeneratedShape generate_airplane(const ShapeOptions& options, std::uint64_t seed);

}  // namespace topomorph
