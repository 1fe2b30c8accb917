// `ffdtb sweep --emit-slurm`: a Slurm job array with one task per shard, and a merge job that
// depends on the whole array (afterok), plus a submit script that queues both.
#pragma once

#include <string>
#include <vector>

namespace ffd::eval {

struct SlurmOptions {
  std::string ffdtb;       // absolute path of the tool
  std::string sweep_file;  // absolute path of the sweep YAML
  std::string out_dir;     // absolute output folder (shared filesystem)
  int shards = 1;
  int jobs = 1;  // workers per task (-j), = cpus-per-task
  std::string time_limit = "02:00:00";
  std::string partition;  // "" = the cluster's default
  std::string job_name = "ffdtb-sweep";
};

// A string quoted for POSIX sh (single quotes).
std::string ShellQuote(const std::string& s);

// Writes sweep_array.sbatch, sweep_merge.sbatch and submit.sh into `dir`; returns their paths.
std::vector<std::string> EmitSlurm(const SlurmOptions& options, const std::string& dir);

}  // namespace ffd::eval
