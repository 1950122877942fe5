// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: every parameter of the GeoTopo correspondence (thesis §3.4-3.5), with the defaults of
// ../shared/design/ALGORITHM-NOTES.md ("Correspondence (GeoTopo)").
#pragma once

#include <cstddef>

namespace topomorph {

/// How the three energy terms combine (ALGORITHM-NOTES "Default energy").
enum class EnergyForm {
  /// The authors' code: one global norm per term over the whole graph, weights normalised by their
  /// sum, E = (w_d Ed + w_c Ec + w_s Es) / (w_d + w_c + w_s) ∈ [0, 1]. Default.
  Code,
  /// Thesis Eq. 3.1: E = Σ_edges Ed + w_c Σ_edges Ec + w_s Es (Ed carries weight 1; unbounded above).
  Thesis,
};

/// How a group's solidity s (input of the split term Es) is measured.
enum class SolidityForm {
  /// The code (ALGORITHM-NOTES "Solidity"): 1 for single parts, 1/n for rotational groups, else the
  /// PCA-line fill ratio of the members clamped to 0.9. Default.
  PcaFill,
  /// Thesis §3.4 ("shape solidity"): Σ member hull volumes / hull volume of the group (CGAL hulls).
  ConvexHull,
};

/// How the turn trials are pre-decided when `GeoTopoOptions::turn_by_alignment` is on.
enum class TurnTest {
  /// Silhouette heights: each shape, stretched to the unit cube by its own box, is cut into bins
  /// along each horizontal axis and the highest sample of each bin is kept (0 for an empty bin);
  /// the L1 distance of these two profiles compares the alignments. Independent of how many parts
  /// or samples a region holds (a footboard of eight bars weighs no more than a panel), so a tall
  /// end (headboard, chair back, tail fin) lines up with the tall end.
  HeightProfile,
  /// HeightProfile when it tells the two alignments apart; when it does not (silhouettes the same
  /// end to end, e.g. most tables), the Chamfer test decides. The default before GroupBoxesFirst.
  ProfileThenChamfer,
  /// Mean nearest-sample distance of the box-normalised sample clouds (a chamfer distance): weighs
  /// every sample, so densely sampled regions (bar boards) dominate whichever end they are at.
  Chamfer,
  /// Both tests, and a verdict only where they do not disagree: ProfileThenChamfer's verdict stands
  /// unless the other test leans the other way (its distances differ by more than 1 mm at unit
  /// height towards the other alignment); then both alignments are searched and the energy decides.
  /// The silhouette reads one feature, the top, and shapes with a tall part at each end (a
  /// velocipede's saddle and handlebar) swap which end is taller from design to design: on the
  /// tuning seed 7 all 14 velocipede pairs the profile put on the wrong side had the chamfer on the
  /// right one, and on chairs, beds and airplanes the two tests never disagreed. Not the default:
  /// on held-out seeds 11, 23, 31 it raised velocipede fine P / R from .744 / .444 to .807 / .477,
  /// but on seed 31 eight bed pairs whose silhouettes were right and chamfer leaned the other way
  /// went to the energy, which turned them wrongly (bed P / R .916 / .923 → .831 / .820).
  Consensus,
  /// Group boxes: each search group (symmetry group or single part) of the shape stretched to the
  /// unit cube by its own box is paired with the nearest group box of the other (centre offset plus
  /// size difference), weighted by its size, both ways.
  GroupBoxes,
  /// GroupBoxes when it tells the two alignments apart, else ProfileThenChamfer. Default (ours).
  /// Where the silhouette reads one feature that swaps ends from design to design (a velocipede's
  /// saddle and handlebar), the boxes of wheels, fork and stay pairs stay put. On the tuning seed 7
  /// the group boxes were clear and right on every chair, bed, airplane and 52 of 56 velocipede
  /// pairs (clear on 2 of 56 tables, one wrong); on held-out seeds 11, 23, 31 clear and right on
  /// every pair of chairs, beds, airplanes and 162 of 168 velocipedes, never wrong, and clear on
  /// only 2 tables. Held-out velocipede fine P / R .744 / .443 → .878 / .507 (every velocipede pair
  /// takes the generator's turn), the other categories unchanged.
  GroupBoxesFirst,
};

/// Which directed search's correspondence is returned (thesis §3.5, "Both directions").
enum class DirectionRule {
  /// The search whose energy summed over the source's contacts (CorrespondenceEnergy::summed,
  /// thesis Eq. 3.1) is lower: the thesis' "least deformation energy", which "often has the result
  /// of leaving extraneous parts of the more complex shape of the input pair unmatched" instead of
  /// forcing them onto parts they are not (a footboard onto legs). Default.
  SummedEnergy,
  /// The search whose energy (the `energy_form` combination, by default bounded and normalised per
  /// term) is lower: the code's rule; the returned energy is then min(forward, backward).
  LowerEnergy,
};

/// Term weights. Code form: w_d = 1.1, w_c = 0.6, w_s = 0.4 normalised by 2.1 (E = 0.524 Ed +
/// 0.286 Ec + 0.190 Es). Thesis form uses only w_c and w_s (thesis §3.4.3: w_c = 0.6, w_s = 0.4).
struct EnergyWeights {
  double deformation = 1.1;
  double connectivity = 0.6;
  double split = 0.4;
};

/// The beam search (thesis §3.5, Fig. 3.7; gates of the code, ORIGINAL-CODE-FACTS §2.5).
struct BeamSearchOptions {
  std::size_t local_width = 4;    ///< k: children kept per expanded node
  std::size_t global_width = 20;  ///< K: partial solutions kept per level (raised to the target group count)
  bool use_gates = true;
  double centre_gate = 0.5;     ///< max distance of normalised group-box centres of a candidate pair
  double increment_gate = 0.3;  ///< max energy increment E_child − E_parent of a kept candidate
  /// Size gate (ours): a group of curves may not take a group of curves whose mean member size
  /// (control-box diagonal over the shape's box diagonal) is below this ratio of the other's
  /// (smaller / larger). Thesis §3.4.1 asks the energy to weigh "the degree of deformation a source
  /// part undergoes", but Ed reads rod directions only, so a small crank bent onto a long seat tube
  /// is cheap. 0 = off (the thesis and the code). Default 0.4, with the array guard
  /// (ReportingOptions::lone_part_array_reach): held-out (seeds 11, 23, 31) fine P / R velocipede
  /// .878 / .507 → .895 / .511 (exact .889 / .541 → .905 / .538), table .854 / .431 → .862 / .425,
  /// airplane .948 / .679 → .953 / .685, chair and bed unchanged. Without the guard, table P fell
  /// to .836: a lone stretcher moved from a pedestal onto the feet array, one wrong pair per foot.
  double size_gate = 0.4;
};

/// How the target is aligned with the source before the searches (thesis §3.5 "Initial alignment";
/// the turn pre-test is ours).
struct AlignmentOptions {
  bool try_turn = true;                 ///< also search with the target turned 180° about +z
  bool align_reflection_planes = true;  ///< quarter-turn the target when the global mirror planes differ
  /// Search the turned alignment only when it is plausible: when the `turn_test` distance of the
  /// shapes in one alignment is below `turn_ambiguity` times that of the other, only the better
  /// alignment is searched (the baseline's front/back test); otherwise both are searched and the
  /// energy decides (the code's and thesis' rule, which alone is chosen with this off).
  bool turn_by_alignment = true;
  TurnTest turn_test = TurnTest::GroupBoxesFirst;
  double turn_ambiguity = 0.9;
  std::size_t profile_bins = 8;  ///< bins per horizontal axis of the HeightProfile test
  /// When the pre-test left the turn ambiguous (both alignments searched), the upright answer is
  /// preferred: a turned search wins only when its direction-rule key (DirectionRule) is below
  /// (1 − turn_energy_margin) times the best upright one. Collections are usually consistently
  /// oriented, and where the silhouettes cannot tell the ends apart small energy differences are
  /// noise, not evidence. 0 = the lower energy decides (the code's and thesis' rule): the default,
  /// because 0.1, which fixes the constructed pairs of issue 15 class 2, lowered held-out table
  /// fine P / R by 0.020 / 0.020 (seeds 7, 11, 23; tuning seed 2026 unchanged). Only with
  /// turn_by_alignment; a clear pre-test verdict is never overruled.
  double turn_energy_margin = 0.0;
};

/// What the reported correspondence adds to the search's one-to-one group assignment (ours; the
/// thesis reports the search's matches only).
struct ReportingOptions {
  /// Report matched repeated groups as a whole: when a source and a target group that are both
  /// translational arrays, rotational arrays of ≥ 5, or rotational fans of curves across the axis
  /// and away from it (spokes, swivel-base feet) are matched, every member pairs with every member
  /// unless positions tell them apart (below; the original's .match output expands to target
  /// groups too).
  bool expand_repeated_groups = true;
  /// In that expansion, members whose positions tell them apart pair one-to-one instead, each with
  /// the counterpart it lies on (member centres in the searched frames, unit height, any turn
  /// applied): same count, and every member within this fraction of the member spacing of one
  /// counterpart (< 1/2, so the partner is unique) — a shape against its copy, turned or noisy.
  /// Arrays of other counts or sizes stay member × member. 0 = always member × member.
  double position_pairing_tolerance = 0.05;
  /// Array guard (ours; lone_part_array_pairs): when a single part and a repeated array were
  /// matched, the part paired with several members (a lone stretcher cloned onto a swivel base's
  /// feet, or the feet merged onto it), and the nearest member's centre lies farther from it than
  /// this fraction of the larger of the two parts' box diagonals, none of those pairs is reported:
  /// the part has no counterpart there. On the tuning seed 7 every single part paired with an array
  /// lay within 0.14 (slats among slats); seed 23's lone table stretcher over four feet lies at
  /// 0.52–0.56. 0 = off: one pair per member, the thesis' and the code's split / merge.
  double lone_part_array_reach = 0.3;
  /// Coverage completion (cover_unmatched_targets): a target part the search left unmatched is also
  /// matched to the source part it lies on, when its samples are on average within this distance of
  /// that part once each shape is stretched onto the other's box (unit-height units); 0 = off, the
  /// thesis' and the code's output, where such parts stay unmatched.
  double cover_distance = 0.05;
  /// Reflection completion (cover_unmatched_by_reflection, after coverage): a target part still
  /// unmatched is matched onto the other shape's left / right pair, or its pair onto the single
  /// part, when the pair folded onto the common mirror plane lies on the single part within this
  /// distance (the coverage test, unit-height units): the thesis' one-to-many split of one fin onto
  /// two, one rear wheel onto a tricycle's two. 0 = off.
  double reflection_cover_distance = 0.05;
  /// Drop reported pairs that fold a flat left / right pair (stabilizers, wings) onto a narrow
  /// single part on the mirror plane (a fin, a fuselage), either way (flat_pair_folds; issue 15
  /// class 4). The one-to-one search must place every source group, and a pair the centre gate
  /// keeps from its counterpart (a low tail's stabilizers against a T-tail's) lands there. Last,
  /// after both completions. false = report them, the thesis' and the code's output.
  bool drop_flat_pair_folds = true;
};

/// Which one-to-many assignments the search may try (thesis §3.5 "split").
struct SplitOptions {
  /// A single source sheet may split onto a group of several target curves only when they are a
  /// translational array (bars, slats: the code's pseudo-split cuts the sheet into strips across
  /// them); not onto two legs at opposite corners or a fan. When a sheet has no other candidate it
  /// may still split onto any group. false = any group, as the code.
  bool sheet_splits_onto_arrays_only = true;
  /// One source curve → several target curves may also split into equal-length pieces (thesis §3.5).
  bool allow_equal_length_cuts = true;
  std::size_t max_cut_pieces = 6;  ///< equal-length cuts into at most this many pieces
};

/// All options of correspond(); aggregates with defaults, set with designated initializers. Every
/// field is listed once more, with its key, flag and help text, in geotopo_option_table.h: what
/// stores record, the CLI offers and presets set all come from there.
struct GeoTopoOptions {
  BeamSearchOptions search{};
  EnergyWeights weights{};
  EnergyForm energy_form = EnergyForm::Code;
  SolidityForm solidity = SolidityForm::PcaFill;
  /// Sample parameters per direction (u = 0, 1/(e-1), …, 1): e per curve, e² per sheet (thesis §3.4.3).
  std::size_t samples_per_direction = 6;
  /// Search over symmetry-group nodes (thesis §3.3); off = every part is its own node ("no symmetry").
  bool use_symmetry = true;
  bool both_directions = true;  ///< also search target → source; `direction_rule` picks the result
  DirectionRule direction_rule = DirectionRule::SummedEnergy;
  AlignmentOptions alignment{};
  ReportingOptions reporting{};
  SplitOptions splits{};
  /// Coarse mode (thesis §3.6.1): when > 0, only the groups holding the N largest-volume source parts
  /// are searched and matched; the other source parts stay unmatched (the one exception to "every
  /// source part ends matched"). In the backward search the searched source is the input target.
  std::size_t coarse_part_count = 0;
  /// Evaluate candidates with the incremental energy (default) or the full-recompute oracle.
  bool incremental_energy = true;
  /// Keep the deformed source graph of the winning search in the result.
  bool keep_deformed = true;
};

}  // namespace topomorph
