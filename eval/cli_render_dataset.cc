#include "eval/cli.h"
namespace ffd::eval {
void AddRenderDatasetCommand(CLI::App&) {}
}
