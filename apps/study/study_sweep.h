// `quadsim sweep SWEEP.yaml`: a grid of flights over mass, wind level, controller, actuation
// mode, seed and any other scenario key (dotted) around a base scenario (thesis §5.4), or,
// with an `envelope:` section, the load envelope: per combination of the other axes, the
// largest mass that still tracks, found by bisection. The file format is documented in apps/studies/README.md.
//
// Determinism: every flight is deterministic and written by index, so the tables (runs.csv,
// runs/*.json, envelope.csv) are byte-identical for any --threads.
#ifndef QUADSIM_APPS_STUDY_SWEEP_H_
#define QUADSIM_APPS_STUDY_SWEEP_H_

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/io/scenario.h"
#include "apps/study/studies.h"
#include "apps/study/study_montecarlo.h"

namespace quadsim {

// Flights per sweep grid (the product of the axis lengths), refused beyond (apps/studies/README.md).
constexpr long long kMaxSweepFlights = 100000;

// One value of a grid axis: the `--set` overrides it applies to the base scenario.
struct AxisValue {
  std::string label;                   // e.g. "10", "thesis3", "smc", "bldc", "2"
  std::vector<std::string> overrides;  // e.g. {"mass=10"}
  // A value of a key axis: where the study file gives it ("SWEEP:LINE: key 'grid.K[i]': "),
  // so that a grid point the scenario refuses because of this value is reported there.
  std::string origin;
};

struct SweepAxis {
  std::string name;               // mass | wind | controller | actuation | seed, or a dotted key
  std::vector<AxisValue> values;
  bool swept = false;             // listed in the file's grid (else the base scenario's value)
  // A key axis (any scenario key, dotted, e.g. "wind.sigma"): each value is applied to the base
  // scenario as `--set name=value`; it adds a runs.csv column named by the key.
  bool key_axis = false;
};

// The thesis gust levels of Table 5-4 (D = A sin(0.1 t) per axis, docs/reproduction.md): "thesis1"
// |D| <= (0.5, 1.5, 3.5), "thesis2" (1, 2, 4), "thesis3" (2, 3, 5) m/s^2 (the largest, also
// called "thesis"). Returns false for other names.
bool ThesisWind(const std::string& name, Eigen::Vector3d* amplitude);

struct EnvelopeSpec {
  bool enabled = false;
  double min = 0.5;          // kg, lowest mass probed (must track, else no limit)
  double max = 20.0;         // kg, highest mass probed
  double resolution = 0.1;   // kg, grid step of the bisection
  // A flight "tracks" when its status is ok and max |p - p_des| over the last final_window of
  // the run is at most final_error (m); final_error <= 0 disables that check.
  double final_error = 0.5;
};

struct SweepSpec {
  // s of wall time one flight of a control-law library may take (0: none; FlyOptions; set by
  // the command line's --time-limit)
  double time_limit = kDefaultLawCallTimeLimit;
  std::string file;                     // the SWEEP.yaml
  std::string base_file;                // the base scenario
  std::string base_text;                // its text, read once; every grid point parses it
  std::vector<std::string> base_overrides;  // `set:` of the sweep file
  StudyPlant plant = StudyPlant::kMujoco;
  // mass, wind, controller, actuation, seed (always, in this order), then the key axes in the
  // order of the file's grid.
  std::vector<SweepAxis> axes;
  double final_window = 0.2;            // fraction of the duration for final_error
  bool figures = true;
  std::string overlay;                  // axis overlaid in one figure ("" = first with > 1 value)
  double trace_dt = 0.01;               // s, trace resolution for the figures
  int max_figure_groups = 24;           // figure sets at most
  EnvelopeSpec envelope;
  // `montecarlo:`: every grid cell flown for each of `samples` seeded draws (no figures).
  MonteCarloSpec montecarlo;
};

SweepSpec LoadSweepSpec(const std::string& path, const std::vector<std::string>& overrides = {});
SweepSpec ParseSweepSpec(const std::string& text, const std::string& file, const std::string& dir,
                         const std::vector<std::string>& overrides = {});

// One grid point.
struct SweepRun {
  int index = 0;
  std::vector<int> value_index;     // per axis
  std::vector<std::string> values;  // per axis, the labels
  std::string label;                // the swept axes: "mass=10 wind=thesis3" ("base" if none)
  Scenario scenario;                // resolved
  Flight flight;
  double mass = 0.0;                // kg, the plant mass flown
  // Monte-Carlo: the grid cell (index in grid order), the sample and its drawn values (as
  // applied, per MonteCarloSpec::draws); -1 and empty otherwise.
  int cell = -1;
  long long sample = -1;
  std::vector<std::string> draws;
};

// The grid points in order (the first axis varies slowest), scenarios resolved and validated;
// with `montecarlo`, every grid point once per sample (run = cell * samples + sample).
// Throws ScenarioError (naming the sweep file and the axis value or draw) on bad input: the
// first bad point in grid order. The points are validated on `threads` threads (<= 0: all
// cores; the result and the error do not depend on it), each distinct model once.
std::vector<SweepRun> ExpandGrid(const SweepSpec& spec, int threads = 0);

struct SweepProgress {
  int done = 0, total = 0;  // flights
  double wall = 0.0;        // s
};
using SweepProgressFn = std::function<void(const SweepProgress&)>;

// Flies every grid point on `threads` threads.
std::vector<SweepRun> RunSweep(const SweepSpec& spec, int threads,
                               const SweepProgressFn& progress = nullptr);

// ---- load envelope

// Largest mass on the grid min + i * resolution (i = 0..N, N = round((max - min) / res)) for
// which `tracks` holds, assuming it holds below some mass and fails above (one transition).
struct MassLimit {
  double limit = NAN;       // kg, largest tracking mass found (NaN: even `min` fails)
  double first_fail = NAN;  // kg, smallest failing mass found (NaN: even `max` tracks)
  std::vector<double> probed;   // kg, in probing order
  std::vector<bool> tracked;    // per probe
};
// Bisection: probes min, then max, then halves the bracket: about log2(N) + 2 flights.
MassLimit BisectMassLimit(double min, double max, double resolution,
                          const std::function<bool(double)>& tracks);
// Linear scan upwards from min until the first failure (reference for the bisection).
MassLimit ScanMassLimit(double min, double max, double resolution,
                        const std::function<bool(double)>& tracks);
// The grid mass of index i (rounded to 1e-9 kg so that labels stay clean).
double GridMass(double min, double resolution, long long i);

// The thesis's load claim (kg, as text) for a controller and wind label (none | thesis3), or "".
std::string ThesisLoadClaim(const std::string& controller, const std::string& wind);

// Does a flight track under the envelope's criterion?
bool Tracks(const EnvelopeSpec& e, const Flight& f);

struct EnvelopeRow {
  std::vector<std::string> values;  // per non-mass axis, labels
  std::string label;
  MassLimit limit;
  std::vector<SweepRun> probes;     // the flights, in probing order
};

// Per combination of the non-mass axes (in parallel on `threads`), the mass limit by bisection.
std::vector<EnvelopeRow> RunEnvelope(const SweepSpec& spec, int threads,
                                     const SweepProgressFn& progress = nullptr);

// Output files (each written atomically). Return the paths written.
std::vector<std::string> WriteSweepOutputs(const std::string& dir, const SweepSpec& spec,
                                           const std::vector<SweepRun>& runs);
std::vector<std::string> WriteEnvelopeOutputs(const std::string& dir, const SweepSpec& spec,
                                              const std::vector<EnvelopeRow>& rows);

// The runs table (header + one row per run) as CSV text; wall times are left out so that the
// table is identical for any thread count.
std::string SweepCsv(const SweepSpec& spec, const std::vector<SweepRun>& runs);

// ---- Monte-Carlo summary

// Metrics summarised per cell (runs.csv column names), and their values in a flight.
const std::vector<std::string>& MonteCarloMetrics();
std::vector<double> MonteCarloMetricValues(const Flight& f);

struct MonteCarloStat {
  double mean = NAN, median = NAN, p5 = NAN, p95 = NAN;  // over the flights that ended ok
};
struct MonteCarloCell {
  int cell = 0;
  std::vector<std::string> values;  // per axis, the labels
  std::string label;
  long long flights = 0, ok = 0;
  std::vector<MonteCarloStat> stats;  // per MonteCarloMetrics()
};
std::vector<MonteCarloCell> SummarizeMonteCarlo(const SweepSpec& spec,
                                                const std::vector<SweepRun>& runs);
// montecarlo.csv and montecarlo.md as text.
std::string MonteCarloCsv(const SweepSpec& spec, const std::vector<MonteCarloCell>& cells);
std::string MonteCarloMarkdown(const SweepSpec& spec, const std::vector<MonteCarloCell>& cells);

}  // namespace quadsim

#endif  // QUADSIM_APPS_STUDY_SWEEP_H_
