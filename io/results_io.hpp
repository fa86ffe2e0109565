#pragma once
/// The sweep's tables: results.csv (one row a run) and cells.csv (one row a cell), written
/// with 17 significant digits so a resumed sweep reads back exactly what it wrote.
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/cells.hpp"
#include "analysis/run_measures.hpp"
#include "config/sweep_config.hpp"

namespace podia {

/// `run,cell,<axes>,state,status,<PODIA_RUN_MEASURES, in order>`.
std::string results_header(const SweepConfig& s);
/// One results row (with its newline).
void append_result(std::string& out, const SweepConfig& s, std::int64_t run, const analysis::RunMeasures& m);
/// Reads the rows of a results file whose last line may be cut (what a kill mid-write leaves:
/// it is dropped). Every other row must be whole: a ConfigError naming file and line for a
/// header that differs (another sweep), a row with too few or too many columns, a cell that is
/// not entirely a number (or a known failure / gait name), or a run number out of place. The
/// file is read whole through io::read_input (a read error is an io::IoError, never fewer rows).
std::vector<analysis::RunMeasures> read_results(const std::string& path, const SweepConfig& s);

std::string cells_header(const SweepConfig& s);
void append_cell(std::string& out, const SweepConfig& s, std::int64_t cell, const analysis::CellStats& c);

}  // namespace podia
