#pragma once
/// The "Beyond the paper" section of `podia reproduce`'s REPORT.md: podia's own studies past
/// the paper (docs/model.md §7), from the sweep presets incline-bias, adhesion, rough and
/// many-feet. Not claims of the paper: nothing here enters analysis/claims.cpp's table.
#include <filesystem>
#include <string>

namespace podia {

/// Runs the four studies into dir/<preset>/ (many-feet: dir/many-feet-N<N>/), each with its
/// sweep figures, and returns the section's Markdown. With `quick` each runs a tiny version
/// (a few cells, one start; many-feet N = 10 and 30 only), which the section says. `level`:
/// the intervals' level (Wilson for fractions, Student t for means). `threads`: as the sweeps'
/// --threads (0: every core). The text holds no timing, so a report run twice says the same.
std::string reproduce_beyond(const std::filesystem::path& dir, bool quick, int threads, double level);

}  // namespace podia
