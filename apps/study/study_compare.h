// `quadsim compare`: BSMC vs SMC vs BSC on the thesis circle (thesis §5.5, Table 5-5,
// Figs. 5.37-5.41): a Markdown and CSV table (IAE per channel, chattering index of each control
// input, peak rotor speed) beside the thesis's, and comparison and chattering figures.
#ifndef QUADSIM_APPS_STUDY_COMPARE_H_
#define QUADSIM_APPS_STUDY_COMPARE_H_

#include <string>
#include <vector>

#include "apps/io/scenario.h"
#include "apps/study/studies.h"

namespace quadsim {

struct CompareSpec {
  // s of wall time one flight of a control-law library may take (0: none; FlyOptions; set by
  // the command line's --time-limit)
  double time_limit = kDefaultLawCallTimeLimit;
  std::string scenario;          // base scenario file (default: apps/scenarios/circle.yaml)
  StudyPlant plant = StudyPlant::kMujoco;
  std::string actuation;         // "" = the scenario's
  double mass = 1.5;             // kg
  double heavy_mass = 12.0;      // kg, SMC's second flight (Fig. 5.40); <= 0: none
  double duration = 0.0;         // s, 0 = the scenario's
  // Gains files per law ("" = apps/gains/{thesis,smc,bsc}.yaml).
  std::string gains_bsmc, gains_smc, gains_bsc;
  double zoom_t0 = 10.0, zoom_t1 = 10.1;  // s, window of the zoomed control figures
  // Also fly the three on the analytic plant with a digital controller held over each step
  // (zero-order hold at 1/dt: control_rate = 1/dt), where sign() chattering shows in
  // the logged inputs and their chattering index.
  bool hold = true;
  // Laws loaded through the C ABI (controller/abi/), flown beside the three (and held too):
  // "LIB.so" or "LIB.so,name=value,..." (declared parameters; path relative to the working
  // folder). Each gives a row named after the law (upper case).
  std::vector<std::string> laws;
};

struct CompareRun {
  std::string name;     // "BSMC", "SMC", "BSC", "SMC 12 kg", "BSMC (hold)", "STA", ...
  std::string controller;  // bsmc | smc | bsc or a loaded law's name (scenario.law set)
  bool hold = false;    // control_rate = 1/dt (zero-order hold) on the analytic plant
  double mass = 0.0;
  std::string gains_file;
  Scenario scenario;
  Flight flight;        // with a trace at every step
};

// The flights of the comparison, scenarios resolved (throws ScenarioError on bad input).
std::vector<CompareRun> PrepareCompare(const CompareSpec& spec);
// Flies them on `threads` threads.
void RunCompare(std::vector<CompareRun>* runs, const CompareSpec& spec, int threads);

// The Markdown table (ours and the thesis's Table 5-5) and the CSV table.
std::string CompareMarkdown(const CompareSpec& spec, const std::vector<CompareRun>& runs);
std::string CompareCsv(const std::vector<CompareRun>& runs, StudyPlant plant);

// compare.md, compare.csv, compare.json and the figures. Returns the paths written.
std::vector<std::string> WriteCompareOutputs(const std::string& dir, const CompareSpec& spec,
                                             const std::vector<CompareRun>& runs);

}  // namespace quadsim

#endif  // QUADSIM_APPS_STUDY_COMPARE_H_
