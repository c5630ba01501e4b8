// The paper's units beside our SI ones: the paper gives lengths in inches and feet, and its
// evidence grids are 128 x 128 cells over 50 ft. Options write `inches(96)` rather than a bare
// 2.4384, so the paper's figure stays readable where it is used.
#pragma once

namespace magellan::controller::base {

inline constexpr double kMetresPerInch = 0.0254;
inline constexpr double kInchesPerMetre = 1.0 / kMetresPerInch;

constexpr double inches(double in) { return in * kMetresPerInch; }
constexpr double feet(double ft) { return ft * 12.0 * kMetresPerInch; }
constexpr double to_inches(double m) { return m * kInchesPerMetre; }

// Paper 3.1: every evidence grid is 128 x 128 cells over 50 ft (15.24 m), a cell 4.6875 in.
inline constexpr int kPaperGridCells = 128;
inline constexpr double kPaperGridSide_m = 15.24;
inline constexpr double kPaperCell_m = kPaperGridSide_m / kPaperGridCells;

}  // namespace magellan::controller::base
