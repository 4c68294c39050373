#pragma once
//! \file pbm/problem.hpp
//! A complete population-balance problem in plain SI structs, its assembly into a Model
//! with its initial state, and its integration over the output times. No files, no
//! printing: the pipeline maps case files onto PbmSpec and writes the results.

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <span>
#include <vector>

#include "compartments/network.hpp"
#include "pbm/grid.hpp"
#include "pbm/integrator.hpp"
#include "pbm/kernels/kernel.hpp"
#include "pbm/mechanisms/growth.hpp"
#include "pbm/mechanisms/nucleation.hpp"
#include "pbm/model.hpp"

namespace hsgsim::pbm {

struct AxisSpec {
  double min = 0.0;   //!< first geometric edge [kg]
  double ratio = 2.0; //!< edge ratio (> 1)
  int sections = 0;   //!< number of sections; 0 on the liquid axis: untracked (1D)
};

enum class InitialShape { exponential, monodisperse, lognormal, table };

struct InitialSpec {
  InitialShape shape = InitialShape::exponential;
  double number = 0.0;       //!< N0 [1/m^3] (every compartment)
  double solid_mass = 0.0;   //!< mean (exponential, monodisperse) or median (lognormal) solid mass [kg]
  double liquid_mass = 0.0;  //!< mean liquid mass [kg] (lognormal: liquid = solid * liquid_mass/solid_mass)
  double sigma_g = 1.5;      //!< lognormal geometric standard deviation (> 1)
  struct Row { double solid_mass, liquid_mass, number; };
  std::vector<Row> rows;     //!< table: granules of given masses [kg, kg, 1/m^3]
};

struct AggregationSpec {
  std::string kernel;            //!< kernel_names()
  std::vector<double> scale;     //!< kernel scale per compartment (pbm::Kernel), size K
};

struct PbmSpec {
  AxisSpec solid, liquid;
  KernelParams material;
  InitialSpec initial;
  std::optional<AggregationSpec> aggregation;
  std::vector<GrowthSpec> growth;           //!< layering and rewetting terms
  std::vector<NucleationSpec> nucleation;
  compartments::Network network = compartments::Network::single();
  double t_start = 0.0;                     //!< [s] the integration starts here (a later stage of a process)
  double t_end = 0.0;                       //!< [s]
  int outputs = 2;                          //!< evenly spaced output times incl. t_start and t_end
  //! The state at t_start (Layout of make_model's model); empty: initial_state(). A process
  //! continues its population from one stage (and network) to the next this way.
  std::vector<double> y0;
  double rtol = 1e-6;
  //! GMRES tolerance factor (CVODE's default). Mass and number do not depend on it: the
  //! integrator projects every Newton correction onto the model's invariants.
  double eps_lin = 0.05;
  //! Positivity. The rates are evaluated on max(N, 0), so the exact solution of the
  //! discrete system stays >= 0; a BDF step can still undershoot 0 (CVODE's error test
  //! bounds the RMS norm of the error, not each component). Default (false): the
  //! positivity projection of pbm::CvodeIntegrator sets what a step leaves below minus the
  //! section's absolute tolerance (an outside accumulator: below 0) to 0 and restores
  //! number and mass exactly; the largest undershoot it removed is reported.
  //! true: CVODE's inequality constraints instead, which set small violations to +0.1 of
  //! the error weight and so create mass (measured: 1e-9 to 2e-5 relative).
  bool constraints = false;
  std::optional<double> atol;               //!< [1/m^3]; default 1e-10 * reference number
  long max_steps = 200000;                  //!< internal steps between two outputs
  //! The integration fails (PbmResult::failed) when more than this fraction of the vessel's
  //! solid mass has left the grid (checked after every internal step): the granules in the
  //! grid then no longer describe the vessel. 1: no limit.
  double max_outside_fraction = 1.0;
};

[[nodiscard]] Grid make_grid(const PbmSpec& s);
[[nodiscard]] std::unique_ptr<Model> make_model(const PbmSpec& s);
//! The initial state on the model's grid: each cell gets the exact number and masses of the
//! initial distribution inside it, placed with cell-average weights; what lies beyond the
//! grid is booked as outside from the start, what lies below its first edge is left out.
[[nodiscard]] std::vector<double> initial_state(const PbmSpec& s, const Model& m);

//! Reference number concentration [1/m^3] that scales the absolute tolerances.
[[nodiscard]] double reference_number(const PbmSpec& s, const std::vector<double>& y0, const Model& m);

//! Reference solid and liquid mass concentrations [kg/m^3]: the largest initial (grid +
//! outside) or nucleated mass of a compartment.
struct ReferenceMass { double solid = 0.0, liquid = 0.0; };
[[nodiscard]] ReferenceMass reference_mass(const PbmSpec& s, const std::vector<double>& y0, const Model& m);

//! CVODE's absolute tolerances, per component: a section's number within atol and its mass
//! (pivot solid + liquid mass x number) within 1e-8 x the reference mass (solid + liquid),
//! whichever is tighter (without the mass bound, a tolerated error of atol granules in the
//! largest sections holds 1e-4 of the mass, which a mass-weighted kernel aggregates at
//! once); the outside accumulators within atol (number) and the sum of the sections' mass
//! tolerances (solid, liquid).
[[nodiscard]] std::vector<double> absolute_tolerances(const PbmSpec& s, const std::vector<double>& y0, const Model& m, double atol);
//! The absolute tolerance on numbers [1/m^3]: PbmSpec::atol, else 1e-10 x reference_number.
[[nodiscard]] double absolute_tolerance(const PbmSpec& s, const std::vector<double>& y0, const Model& m);
//! The integrator's options for the problem (without a stop callback): tolerances, the
//! positivity projection (a section may undershoot 0 by its own absolute tolerance, an
//! outside accumulator not at all), and the invariants' metric (1 / the granule mass at a
//! section's pivot, 1 for an outside mass), so that every correction keeping number and
//! mass is the same fraction of each component's own change.
[[nodiscard]] IntegratorOptions integrator_options(const PbmSpec& s, const Model& m, const std::vector<double>& y0);

struct PbmResult {
  std::vector<double> time;                 //!< output times reached [s]
  std::vector<std::vector<double>> state;   //!< one state per output time
  IntegratorStats stats;
  double atol = 0.0;                        //!< the absolute tolerance on numbers [1/m^3]
  std::vector<double> tolerances;           //!< CVODE's absolute tolerance of every component
  bool failed = false;
  std::string failure;                      //!< CVODE's flag and message
  double failure_time = std::numeric_limits<double>::quiet_NaN();
  //! The stop callback ended the integration at stop_time (between two output times).
  bool stopped = false;
  double stop_time = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> last_good;            //!< the state at failure_time or stop_time
};

//! Called after each output time with (time, stats); return false to stop early.
using Observer = std::function<bool(double, const IntegratorStats&)>;
//! Asked between CVODE's internal steps with the time reached [s]; true ends the
//! integration there (PbmResult::stopped, the state in last_good).
using StopRequest = std::function<bool(double)>;

//! Called after each output time after t_start with (time, state there); false ends the
//! integration at that output (a process re-solves its flow when the granules have moved).
using StateWatch = std::function<bool(double, std::span<const double>)>;

//! Integrates the problem; a numerical failure is reported in the result (failed), never
//! thrown, so the caller can write what was reached; so is a stop request (stopped).
[[nodiscard]] PbmResult integrate(const PbmSpec& s, Model& model, const Observer& observe = {}, const StopRequest& stop = {},
                                  const StateWatch& watch = {});

}  // namespace hsgsim::pbm
