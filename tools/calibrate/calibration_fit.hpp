#pragma once
// Fits per-operation costs (and, with `network`, MPI-level latency and bandwidth) to named rows
// of a reference table, through the engine that predicts.
//
// The parameters are the six per-operation costs of sim::CostModel (sim::cost_parameter_names;
// the byte codecs' four costs are never fitted: no reference row uses a codec, so they keep the
// priors' values, and write_calibration copies them) and, with `network`, the latency and the
// inverse bandwidth. The fitted cells are each row's T_cpy and T_cal (and T_com): their mean per
// processor over the scenario's views. A linear surrogate maps the parameters to the cells from
// the work traces' counters (T_cpy and T_cal are exactly linear in the costs; T_com is
// latencies x L + bytes / B, contention-free); a per-cell factor, measured by replaying the
// traces in SimGrid with the candidate parameters, corrects it to what the engine predicts
// (contention, cross-traffic, the MPI protocol). The fit alternates a least squares
// on the surrogate (bounded: Stark-Parker BVLS, least_squares.hpp, within the priors' [bounds]
// and the platform's [network] ranges) and an engine replay, until the surrogate
// equals the engine on every fitted cell to `engine_tolerance`.
//
// Identifiability first: the Jacobian of the relative residuals against log-parameters at the
// priors says which parameters the cells determine. By default the fit takes the largest
// leading set of the Jacobian's pivoted-QR order with condition number <= max_condition, and
// holds the others at their priors; `fit` names the set instead, and a set the cells cannot
// determine is refused (require_identifiable's message). Never more parameters than cells.
//
// Uncertainty: the surrogate is solved again on bootstrap resamples of the views, with the
// engine corrections of the main fit frozen and the paper's cells fixed, so the spread is that
// of our scene's views (each resample's held-out predictions, replayed in the engine, give
// their 5-95 % interval). With `cross_validation`, a fit through the engine on all the other
// reference rows predicts each row (leave-one-row-out); it fits the parameters those rows
// determine, whatever `fit` says.
#include "tools/calibrate/identifiability.hpp"
#include "tools/run/engine_cells.hpp"
#include "tools/study/reference_table.hpp"
#include "tools/study/scenario.hpp"
#include "tools/study/scene.hpp"

#include "sim/model/cost_model.hpp"
#include "sim/model/platform.hpp"

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace sortlast::app {

struct FitOptions {
  std::vector<std::string> rows;
  bool network = false;
  std::string priors;
  CacheOptions cache;
  std::vector<std::string> fit; // parameters to fit (empty: the identifiable set)
  double max_condition = 10;    // of the fitted parameters' Jacobian
  int bootstrap = 30;           // resamples of the views (0: no spread, no intervals)
  bool cross_validation = true; // leave-one-row-out over the reference's rows
  double engine_tolerance = 0.005;
  int max_iterations = 10;
  int jobs = 2; // cases recorded in parallel when the cache lacks their traces
  // what the cells come from, for the calibration file's header
  std::string target_description = "the reference table's rows (one Pentium III 1 GHz CPU)";
  // the calibration file's [calibration] compute_host and platform (what the costs are of)
  std::string compute_host, platform;
};

struct FitResult {
  sim::CostModel costs;
  std::optional<sim::NetworkOverride> network;
  struct Parameter {
    std::string name;
    double prior = 0, value = 0;
    bool fitted = false;
    double spread = 0; // bootstrap standard deviation (fitted parameters)
    // the bounds the fit held it in (the priors' [bounds], the platform's ranges; for
    // inv_bandwidth_s_per_B the inverse of bandwidth_range_Bps), and for a fitted parameter
    // that ended on one, which: "low" or "high" (empty: inside, or not fitted)
    double low = 0, high = std::numeric_limits<double>::infinity();
    std::string at_bound;
  };
  std::vector<Parameter> parameters;
  Identifiability at_prior;        // every parameter's Jacobian at the priors
  Identifiability fitted_at_prior; // the fitted parameters' at the priors (what chose them)
  Identifiability fitted_set;      // the fitted parameters' at the solution
  int iterations = 0;
  double engine_discrepancy = 0; // max |surrogate / engine - 1| over the fitted cells
  struct Cell {
    std::string row, part;
    double target_ms, fitted_ms; // fitted: the engine's at the solution
  };
  std::vector<Cell> cells;
  struct Prediction {
    std::string row;
    double paper_ms, predicted_ms, low_ms = 0, high_ms = 0; // T_all; interval: bootstrap 5-95 %
  };
  std::vector<Prediction> held_out;
  std::vector<Prediction> leave_one_out; // predicted: fitted on every other row
  int bootstrap = 0;
  std::string bounds_source; // the priors' and the platform's, one after the other
};

// One line per fitted parameter that ended on a bound, e.g. "over_per_pixel = 1.8e-07 s on its
// high bound (bounds [4.5e-08, 1.8e-07], prior 9e-08)"; bandwidth is stated as bandwidth_Bps.
// A fit on a bound means the scene or the model is wrong (docs/scene-identification.md).
std::vector<std::string> at_bound_lines(const FitResult& fit);

// The parameters' names in the fit's order: the six costs, then latency_s and
// inv_bandwidth_s_per_B.
std::vector<std::string> fit_parameter_names(bool network);

FitResult fit_calibration(const ReferenceTable& ref, const Scenario& scenario,
                          const sim::PlatformSpec& platform, const FitOptions& options);

// Writes the calibration file (TOML, atomically) with the command that produced it.
void write_calibration(const std::string& path, const FitResult& fit, const FitOptions& options,
                       const std::string& command);

} // namespace sortlast::app
