#pragma once
/// The sweep's tables: results.csv (one row a run) and cells.csv (one row a cell), written
/// with 17 significant digits so a resumed sweep reads back exactly what it wrote.
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/cells.hpp"
#include "analysis/run_measures.hpp"
#include "ensemble/sweep.hpp"

namespace podia {

/// `run,cell,<axes>,state,status,failure,failure_time,gait,<measures>`.
std::string results_header(const SweepSpec& s);
/// One results row (with its newline).
void append_result(std::string& out, const SweepSpec& s, std::int64_t run, const analysis::RunMeasures& m);
/// Reads the complete rows of a (possibly cut) results file; throws ConfigError if the file
/// does not belong to this sweep (header differs, or run numbers out of order).
std::vector<analysis::RunMeasures> read_results(const std::string& path, const SweepSpec& s);

std::string cells_header(const SweepSpec& s);
void append_cell(std::string& out, const SweepSpec& s, std::int64_t cell, const analysis::CellStats& c);

}  // namespace podia
