// `mvrp options`: the key tables of the scene file's `estimator:`, `acquisition:` and `detectors:`
// sections as
// Markdown, from the one declaration of each options struct (util/options.h). docs/scenes.md holds
// this output between its GENERATED OPTION TABLES markers (scripts/gen_option_docs.py writes it;
// the app.OptionsDoc test fails when the two drift apart).
#include <iostream>

#include "app/commands.h"
#include "estimator/acquisition.h"
#include "estimator/mvrp.h"
#include "vision/detector.h"

namespace mvrp {

std::string OptionTablesMarkdown() {
  return "### `estimator:` (estimator/mvrp.h, estimator/integrity.h)\n\n" + MvrpOptionsMarkdown() +
         "\n### `acquisition:` (estimator/acquisition.h)\n\n" + AcquisitionOptionsMarkdown() +
         "\n### `detectors:` (vision/)\n\n" + DetectorOptionsMarkdown();
}

int RunOptionsCommand() {
  std::cout << OptionTablesMarkdown();
  return 0;
}

}  // namespace mvrp
