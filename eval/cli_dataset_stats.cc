#include "eval/cli.h"
namespace ffd::eval {
void AddDatasetStatsCommand(CLI::App&) {}
}
